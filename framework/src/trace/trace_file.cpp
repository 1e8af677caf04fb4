// TOML trace files (docs/trace.md), validated against trace_file_schema() like a scenario: every error collected,
// unknown keys with "did you mean", each at file:line:column. A [model] with `scenario` is a simulation-backed
// trace (sim_trace_file.cpp) and never reaches this reader.
#include <filesystem>

#include <fmt/format.h>

#include "granum/config/toml.hpp"
#include "granum/config/validate.hpp"
#include "granum/trace/trace_spec.hpp"

namespace granum::trace {

namespace fs = std::filesystem;

const ParamSchema& trace_file_schema() {
  static const ParamSchema s = {
      ParamSpec::table(
          "model", "The measured data and the model declared for them",
          {ParamSpec::string("data", "CSV of the measurements, relative to this file"),
           ParamSpec::string_list("factors", "Factor columns (an array, or one string \"A,B\")"),
           ParamSpec::string_list("response", "The response column, or several replicate columns (wide form)"),
           ParamSpec::string("replicates", "Several response columns: fit every value, or their row means")
               .one_of({"all", "mean"})
               .def("all"),
           ParamSpec::string("terms", "Declared model: linear, 2fi, quadratic, cubic or a term list").def("quadratic"),
           ParamSpec::string("run_order", "Column of the run order (the drift candidate)").opt(),
           ParamSpec::string("run_id", "Column of run ids: observations sharing one are sub-samples of one run").opt(),
           ParamSpec::string_list("covariates", "Columns measured per run (covariate:NAME candidates)").opt(),
           ParamSpec::real("alpha", "", "Significance level of the tests").above(0).below(1).def(0.05),
           ParamSpec::real("noise_sd", "", "Declared sd of one observation's noise, in the response's unit")
               .positive()
               .opt(),
           ParamSpec::string("title", "Title of the report (default: Trace of FILE)").opt()}),
      ParamSpec::table("output", "Where the results go, relative to this file (none: the Markdown report on "
                                 "standard output)",
                       {ParamSpec::string("json", "The JSON report").opt(),
                        ParamSpec::string("report", "A Markdown report").opt(),
                        ParamSpec::string("plot", "An SVG plot of the residuals (and the Box-Cox profile, the "
                                                  "residuals against run order beside it)")
                            .opt()})
          .opt(),
      ParamSpec::table_list("candidates", "The effects the declared model may lack, tried in rank order",
                            {ParamSpec::string("name", "A term (A3, AB2, ...), tan_deg, boxcox, log, sqrt, drift or "
                                                       "covariate:NAME")}),
  };
  return s;
}

namespace {
// `factors = "A,B"` is accepted like on the command line: the string becomes the array the schema expects.
void split_list_strings(toml::table& model) {
  for (const char* key : {"factors", "response", "covariates"}) {
    const toml::node* n = model.get(key);
    if (n == nullptr || !n->is_string()) continue;
    toml::array list;
    std::string cur;
    for (char c : std::string(*n->as_string()) + ",") {
      if (c == ',') {
        if (!cur.empty()) list.push_back(cur);
        cur.clear();
      } else if (c != ' ') {
        cur += c;
      }
    }
    model.insert_or_assign(key, std::move(list));
  }
}
}  // namespace

TraceSpec read_trace_file(const std::string& path) {
  toml::table root = read_toml_file(path, "trace file");
  if (toml::table* model = root["model"].as_table()) split_list_strings(*model);
  Diagnostics diags;
  const ParamTable p = validate_table(root, trace_file_schema(), "", diags, nullptr);
  diags.throw_if_any();

  const fs::path dir = fs::path(path).parent_path();
  const auto resolve = [&](const std::string& f) { return f.empty() || fs::path(f).is_absolute() ? f : (dir / f).string(); };
  const ParamTable& m = p.table("model");
  TraceSpec s;
  s.data_as_written = m.string("data");
  s.data.path = resolve(s.data_as_written);
  s.data.factors = m.string_list("factors");
  s.data.responses = m.string_list("response");
  s.data.replicates = m.string("replicates") == "mean" ? ReplicateMode::Mean : ReplicateMode::All;
  s.model = m.string("terms");
  if (m.has("run_order")) s.data.run_order = m.string("run_order");
  if (m.has("run_id")) s.data.run_id = m.string("run_id");
  if (m.has("covariates")) s.data.covariates = m.string_list("covariates");
  s.alpha = m.real("alpha");
  if (m.has("noise_sd")) s.noise_sd = m.real("noise_sd");
  s.title = m.has("title") ? m.string("title") : "Trace of " + fs::path(path).filename().string();
  if (p.has("output")) {
    const ParamTable& out = p.table("output");
    if (out.has("json")) s.json = resolve(out.string("json"));
    if (out.has("report")) s.report = resolve(out.string("report"));
    if (out.has("plot")) s.plot = resolve(out.string("plot"));
  }
  for (const auto& c : p.table_list("candidates")) s.candidates.push_back(c->string("name"));
  if (s.candidates.empty()) p.fail("candidates", "no [[candidates]]");
  return s;
}

}  // namespace granum::trace
