#pragma once
// What a finished campaign says: the response surface of each response over its finished points (fit_NAME.json)
// and, for every response with a target goal, the desirability optimum (optimum_NAME.json). `granum study run`
// calls it after the campaign; a script or a test that holds a CampaignResult calls it the same way.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "granum/campaign/campaign_runner.hpp"
#include "granum/campaign/study_file.hpp"

namespace granum::campaign {

struct CampaignAnalysis {
  std::vector<std::string> failed_points;  // "p003_r1 (reason)" of each point that did not finish
  std::vector<std::filesystem::path> fits;       // fit_NAME.json written
  std::vector<std::filesystem::path> optima;     // optimum_NAME.json written
  std::vector<std::string> errors;               // a response that could not be fitted or optimised, and why
  bool refused = false;  // points failed and drop_failed was not given: nothing fitted on an incomplete design
  bool ok() const { return !refused && errors.empty(); }
};

// Fits every response of `spec` over the done points of `result` into `output`. Failed points refuse the fit unless
// drop_failed (then they are left out, with a warning on `err`). One line per fit and the optimiser's report go to
// `out`; refusals, warnings and errors to `err`.
CampaignAnalysis analyse_campaign(const StudySpec& spec, const CampaignResult& result,
                                  const std::filesystem::path& output, bool drop_failed, std::ostream& out,
                                  std::ostream& err);

}  // namespace granum::campaign
