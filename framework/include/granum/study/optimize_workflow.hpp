#pragma once
// Desirability optimisation over fitted response surfaces, as `granum study optimize` and `granum study run` do
// it: the fits read back, a goal per response, the best point, the solution set (the iso-line of a single
// reachable target, points on its iso-surface for more factors, else the points of best desirability), a
// reference point's distance to it; then the report, the JSON and the contour plots.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "granum/study/desirability.hpp"
#include "granum/study/iso_line.hpp"
#include "granum/study/response_model.hpp"

namespace granum::study {

// A fitted model and the factor box of the design it was fitted on.
struct FitFile {
  std::string path;     // names the response when the model has no name
  ResponseModel model;
  Box design_box;       // factor_min / factor_max of the fit, else the coding's -1 .. +1
};

// From fit_to_json output (`path` for the messages). Throws std::invalid_argument at "path:1:1: error: ...".
FitFile fit_file_from_json(const nlohmann::json& j, const std::string& path);
// Reads each file; the fits must share their factors. Throws at "path:1:1: error: ..." on bad files.
std::vector<FitFile> read_fit_files(const std::vector<std::string>& paths);

struct OptimizeGoal {
  GoalKind kind = GoalKind::Target;
  double target = 0;                    // for GoalKind::Target
  std::optional<double> lower, upper;   // desirability limits; default: the model's range over the box, widened to
                                        // contain the target, so that d = 1 exactly on the iso-line
};

struct OptimizeRequest {
  std::vector<FitFile> fits;                     // over the same factors
  std::vector<OptimizeGoal> goals;               // one per fit
  std::optional<Box> box;                        // default: the first fit's design box
  std::optional<Eigen::VectorXd> reference_point;  // actual units, one value per factor
  std::optional<double> spacing;                 // of the iso-line's points (default: IsoLineOptions)
  std::string json, plot_dir;                    // outputs, "" for none
};

struct Optimum {
  Box box;
  std::vector<ResponseGoal> goals;               // one per fit, with the limits used
  std::vector<Extremes> extremes;                // each model over the box
  std::vector<bool> reachable;                   // per response: a target inside the model's range
  std::vector<DesirabilitySolution> ranked;      // maximize_desirability, best first
  enum class SetKind { IsoLine, IsoSurface, BestDesirability } set_kind = SetKind::BestDesirability;
  std::optional<IsoLine> iso;                    // SetKind::IsoLine
  std::vector<Eigen::VectorXd> solutions;        // the solution set's points
  std::vector<double> solution_desirability;     // per point, SetKind::BestDesirability only
  std::optional<Eigen::Vector2d> nearest;        // the iso-line's point nearest to the reference point
  double nearest_distance = 0;

  const DesirabilitySolution& best() const { return ranked.front(); }
  bool all_reachable() const;
};

// Throws std::invalid_argument when the goals do not match the fits.
Optimum optimize(const OptimizeRequest& request);
nlohmann::json optimum_to_json(const OptimizeRequest& request, const Optimum& optimum);
// The readable report; a target out of reach is also warned about on `warnings`.
void write_optimum_report(const OptimizeRequest& request, const Optimum& optimum, std::ostream& out,
                          std::ostream& warnings);
// The JSON and the contour plots the request names, each announced on `out`.
void write_optimum_files(const OptimizeRequest& request, const Optimum& optimum, std::ostream& out);
// optimize, write_optimum_report, write_optimum_files.
Optimum run_optimize(const OptimizeRequest& request, std::ostream& out, std::ostream& warnings);

}  // namespace granum::study
