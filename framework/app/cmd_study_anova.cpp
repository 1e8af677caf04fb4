// `granum study anova DATA.csv --group COL --response COL [--by COL] [--alpha A]`: read into a study::AnovaRequest.
#include <iostream>

#include "granum/study/anova_workflow.hpp"
#include "study_commands.hpp"

namespace granum::cli {

int study_anova(const std::vector<std::string>& args) {
  OptionSpec spec;
  spec.valued = {"group", "response", "by", "alpha", "json"};
  const Arguments a = Arguments::parse(args, spec, "anova");
  study::AnovaRequest rq;
  rq.data = study_input(a);
  rq.group = a.need("group");
  rq.response = a.need("response");
  rq.by = a.value("by");
  rq.alpha = a.number("alpha").value_or(0.05);
  if (!(rq.alpha > 0 && rq.alpha < 1)) throw ArgumentError("--alpha must be in (0, 1)");
  rq.json = a.value("json");
  study::run_anova(rq, std::cout);
  return kOk;
}

}  // namespace granum::cli
