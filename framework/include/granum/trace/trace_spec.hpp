#pragma once
// One surrogate-level trace as a typed request: from a TOML trace file (read_trace_file) or filled in by a front
// end, then run and written by run_trace_spec.
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "granum/params.hpp"
#include "granum/trace/dataset.hpp"

namespace granum::trace {

// Everything one trace run needs.
struct TraceSpec {
  DataSpec data;
  std::string model = "quadratic";
  std::vector<std::string> candidates;
  double alpha = 0.05;
  double noise_sd = std::numeric_limits<double>::quiet_NaN();  // declared sd of one observation's noise, or NaN
  std::string json, report, plot;  // output paths; none given: the Markdown report goes to the report stream
  std::string title = "Trace";
  std::string data_as_written;  // the data path as the user wrote it (reported instead of the resolved path)
};

// Reads a TOML trace file (see docs/trace.md), validated against trace_file_schema(). Relative paths are resolved
// against the file's folder. Throws ConfigError (every error, each at file:line:column) on bad input.
TraceSpec read_trace_file(const std::string& path);
// The schema of a trace file: validation, `granum plugins show trace-file` and the reference manual.
const ParamSchema& trace_file_schema();

// Runs a spec: reads the data, traces, writes the outputs (atomically) and prints the decision on `out` (and the
// Markdown report there when no output file is named). Throws std::invalid_argument / io::CsvError on bad input;
// notes go to `notes`.
void run_trace_spec(const TraceSpec& spec, std::ostream& out, std::ostream& notes);

}  // namespace granum::trace
