#pragma once
// Formatting of a TraceResult: trace.json (stable keys, see docs/trace.md), a Markdown report and an SVG plot
// of the per-condition residuals before and after.
#include <string>

#include <nlohmann/json.hpp>

#include "granum/trace/trace.hpp"

namespace granum::trace {

nlohmann::json trace_to_json(const TraceResult& r);
std::string trace_to_markdown(const TraceResult& r, const std::string& title = "Trace");
std::string residual_plot_svg(const TraceResult& r);

}  // namespace granum::trace
