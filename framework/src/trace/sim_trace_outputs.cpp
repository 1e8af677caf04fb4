// A simulation-backed trace run end to end: the loop, then its outputs from one rank.
#include <filesystem>
#include <ostream>

#include "granum/campaign/mpi_context.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/io/json_file.hpp"
#include "granum/trace/simulation_trace.hpp"

namespace granum::trace {

namespace fs = std::filesystem;


void run_and_write_simulation_trace(const SimTraceSpec& spec, const SimTraceOptions& options, std::ostream& out) {
  const SimTraceResult r = run_simulation_trace(spec, options);
  if (!campaign::mpi_primary()) return;  // one writer of the files
  nlohmann::json j = sim_trace_to_json(r);
  j["trace_file"] = spec.file.string();
  j["scenario"] = spec.scenario.string();
  j["data"] = spec.data_as_written;
  if (spec.json.has_parent_path()) fs::create_directories(spec.json.parent_path());
  io::write_json(spec.json, j);
  if (!spec.report.empty()) granum::write_output_file(spec.report, sim_trace_to_markdown(r, spec.title));
  if (!spec.plot.empty()) granum::write_output_file(spec.plot, sim_residual_plot_svg(r));
  out << r.decision << "\n";
}

}  // namespace granum::trace
