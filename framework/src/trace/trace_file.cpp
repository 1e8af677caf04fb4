// TOML trace files:
//   [model]
//   data = "table7.csv"            # relative to this file
//   factors = ["A", "B"]
//   response = "y"                 # or ["rep1", "rep2", ...] (wide replicate columns)
//   replicates = "all"             # or "mean"
//   terms = "quadratic"
//   run_order = "run"              # optional
//   run_id = "seed"                # optional: observations sharing it are sub-samples of one run
//   covariates = ["T"]             # optional
//   alpha = 0.05                   # optional
//   noise_sd = 0.5                 # optional: declared sd of one observation's noise
//   [output]
//   json = "trace.json"            # required; report, plot optional; relative to this file
//   [[candidates]]
//   name = "A3"
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/config/toml.hpp"
#include "granum/trace/trace_cli.hpp"

namespace granum::trace {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void fail(const std::string& file, const toml::source_region& where, const std::string& msg) {
  throw std::runtime_error(fmt::format("{}:{}:{}: error: {}", file, where.begin.line ? where.begin.line : 1,
                                       where.begin.column ? where.begin.column : 1, msg));
}

std::string get_string(const std::string& file, const toml::table& t, const char* key, bool required,
                       const toml::source_region& parent) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) fail(file, parent, fmt::format("missing key '{}'", key));
    return {};
  }
  if (!n->is_string()) fail(file, n->source(), fmt::format("'{}' must be a string", key));
  return std::string(*n->as_string());
}

std::vector<std::string> get_strings(const std::string& file, const toml::table& t, const char* key, bool required,
                                     const toml::source_region& parent) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) fail(file, parent, fmt::format("missing key '{}'", key));
    return {};
  }
  std::vector<std::string> out;
  if (n->is_string()) {
    // "A,B" is accepted like on the command line.
    std::string s(*n->as_string()), cur;
    for (char c : s + ",") {
      if (c == ',') { if (!cur.empty()) out.push_back(cur); cur.clear(); }
      else if (c != ' ') cur += c;
    }
    return out;
  }
  if (!n->is_array()) fail(file, n->source(), fmt::format("'{}' must be a string or an array of strings", key));
  for (const auto& e : *n->as_array()) {
    if (!e.is_string()) fail(file, e.source(), fmt::format("'{}' must hold strings", key));
    out.emplace_back(*e.as_string());
  }
  return out;
}
}  // namespace

TraceSpec read_trace_file(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    fail(path, e.source(), std::string(e.description()));
  }
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) { return p.empty() || fs::path(p).is_absolute() ? p : (dir / p).string(); };
  TraceSpec s;
  const toml::source_region top = root.source();
  const toml::table* model = root["model"].as_table();
  if (!model) fail(path, top, "missing table [model]");
  const auto& mr = model->source();
  s.data_as_written = get_string(path, *model, "data", true, mr);
  s.data.path = resolve(s.data_as_written);
  s.data.factors = get_strings(path, *model, "factors", true, mr);
  s.data.responses = get_strings(path, *model, "response", true, mr);
  const std::string rep = get_string(path, *model, "replicates", false, mr);
  if (rep == "mean") s.data.replicates = ReplicateMode::Mean;
  else if (rep.empty() || rep == "all") s.data.replicates = ReplicateMode::All;
  else fail(path, model->get("replicates")->source(), "replicates must be \"all\" or \"mean\"");
  const std::string terms = get_string(path, *model, "terms", false, mr);
  if (!terms.empty()) s.model = terms;
  s.data.run_order = get_string(path, *model, "run_order", false, mr);
  s.data.run_id = get_string(path, *model, "run_id", false, mr);
  s.data.covariates = get_strings(path, *model, "covariates", false, mr);
  if (const toml::node* a = model->get("alpha")) {
    if (!a->is_number()) fail(path, a->source(), "alpha must be a number");
    s.alpha = a->value<double>().value_or(0.05);
    if (!(s.alpha > 0 && s.alpha < 1)) fail(path, a->source(), "alpha must lie in (0, 1)");
  }
  if (const toml::node* a = model->get("noise_sd")) {
    if (!a->is_number()) fail(path, a->source(), "noise_sd must be a number");
    s.noise_sd = a->value<double>().value_or(0.0);
    if (!std::isfinite(s.noise_sd) || !(s.noise_sd > 0)) fail(path, a->source(), "noise_sd must be a positive number");
  }
  s.title = get_string(path, *model, "title", false, mr);
  if (s.title.empty()) s.title = "Trace of " + fs::path(path).filename().string();
  const toml::table* out = root["output"].as_table();
  if (!out) fail(path, top, "missing table [output] (json = \"trace.json\" at least)");
  s.json = resolve(get_string(path, *out, "json", true, out->source()));
  s.report = resolve(get_string(path, *out, "report", false, out->source()));
  s.plot = resolve(get_string(path, *out, "plot", false, out->source()));
  const toml::node* cands = root.get("candidates");
  if (!cands) fail(path, top, "no [[candidates]]");
  if (!cands->is_array_of_tables()) fail(path, cands->source(), "candidates must be an array of tables ([[candidates]])");
  for (const auto& c : *cands->as_array()) {
    const toml::table& t = *c.as_table();
    s.candidates.push_back(get_string(path, t, "name", true, t.source()));
  }
  return s;
}

}  // namespace granum::trace
