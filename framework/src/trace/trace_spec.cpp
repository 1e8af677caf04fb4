// One surrogate-level trace from its spec: the data read, the trace run, trace.json, the Markdown report and the
// SVG plots written. All numeric work is in run_trace.
#include "granum/trace/trace_spec.hpp"

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/core/atomic_file.hpp"
#include "granum/io/json_file.hpp"
#include "granum/trace/trace.hpp"
#include "granum/trace/trace_report.hpp"

namespace granum::trace {

namespace fs = std::filesystem;

namespace {

// OUT.svg (residual per condition), and next to it OUT_boxcox.svg and, with a run order column, OUT_run_order.svg.
void write_plots(const std::string& plot, const TraceResult& r, std::ostream& notes) {
  granum::write_output_file(plot, residual_plot_svg(r));
  const fs::path p(plot);
  auto beside = [&](const char* suffix) {
    return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
  };
  if (const std::string svg = boxcox_profile_svg(r); !svg.empty()) granum::write_output_file(beside("_boxcox"), svg);
  else notes << "granum trace: note: no Box-Cox plot: " << r.boxcox_profile.message << "\n";
  if (const std::string svg = run_order_svg(r); !svg.empty()) granum::write_output_file(beside("_run_order"), svg);
}

// A constant response has no residual to trace: any test on it would read rounding noise.
void require_varying_response(const TraceData& data) {
  if (data.y.size() > 0 && data.y.maxCoeff() - data.y.minCoeff() <= 1e-9 * std::max(1.0, data.y.cwiseAbs().maxCoeff()))
    throw std::invalid_argument(fmt::format("{}: the response is constant ({} values, all {:.12g} to rounding): nothing to trace",
                                            data.source, data.y.size(), data.y(0)));
}

nlohmann::json spec_data_json(const TraceSpec& spec) {
  return {{"path", spec.data_as_written.empty() ? spec.data.path.string() : spec.data_as_written},
          {"responses", spec.data.responses},
          {"replicates", spec.data.replicates == ReplicateMode::All ? "all" : "mean"},
          {"model", spec.model},
          {"noise_sd", io::finite_or_null(spec.noise_sd)}};
}

}  // namespace

void run_trace_spec(const TraceSpec& spec, std::ostream& out, std::ostream& notes) {
  const TraceData data = read_trace_data(spec.data);
  require_varying_response(data);
  const SurrogateModel model = make_surrogate(data, spec.model);
  const auto candidates = parse_candidates(spec.candidates, data.factors);
  if (candidates.empty()) throw std::invalid_argument("no candidates given");
  TraceOptions o;
  o.alpha = spec.alpha;
  o.noise_sd = spec.noise_sd;
  o.boxcox_profile = !spec.plot.empty();  // only the picture needs it
  const TraceResult r = run_trace(data, model, candidates, o);
  nlohmann::json j = trace_to_json(r);
  j["data"] = spec_data_json(spec);
  if (!spec.json.empty()) {
    if (fs::path(spec.json).has_parent_path()) fs::create_directories(fs::path(spec.json).parent_path());
    io::write_json(spec.json, j);
  }
  if (!spec.report.empty()) granum::write_output_file(spec.report, trace_to_markdown(r, spec.title));
  if (!spec.plot.empty()) write_plots(spec.plot, r, notes);
  // Asked for no file: the report is the answer, on the terminal.
  if (spec.json.empty() && spec.report.empty() && spec.plot.empty()) out << trace_to_markdown(r, spec.title);
  out << r.decision << "\n";
}

}  // namespace granum::trace
