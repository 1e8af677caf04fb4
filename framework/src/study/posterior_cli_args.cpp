// Option parsing of the posterior subcommands.
#include "granum/study/posterior_cli_args.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/core/atomic_file.hpp"
#include "granum/io/csv_table.hpp"
#include "granum/study/posterior_data.hpp"

namespace granum::study {

std::string CliArgs::need(const std::string& k) const {
  if (!has(k) || opt.at(k).front().empty()) throw std::invalid_argument(fmt::format("'{}' needs --{}", command, k));
  return opt.at(k).front();
}

CliArgs parse_cli_args(const std::vector<std::string>& a, const std::vector<std::string>& single,
                       const std::vector<std::string>& repeatable) {
  CliArgs r;
  r.command = a.at(0);
  for (std::size_t i = 1; i < a.size(); ++i) {
    const std::string& s = a[i];
    if (s.rfind("--", 0) == 0) {
      std::string key = s.substr(2), value;
      const auto eq = key.find('=');
      const bool inline_value = eq != std::string::npos;
      if (inline_value) { value = key.substr(eq + 1); key = key.substr(0, eq); }
      const bool rep = std::find(repeatable.begin(), repeatable.end(), key) != repeatable.end();
      if (!rep && std::find(single.begin(), single.end(), key) == single.end())
        throw std::invalid_argument(fmt::format("unknown option '--{}' for '{}'", key, r.command));
      if (!inline_value) {
        if (i + 1 >= a.size()) throw std::invalid_argument(fmt::format("option '--{}' needs a value", key));
        value = a[++i];
      }
      if (!rep && r.has(key)) throw std::invalid_argument(fmt::format("option '--{}' given twice", key));
      r.opt[key].push_back(value);
    } else if (r.input.empty()) {
      r.input = s;
    } else {
      throw std::invalid_argument(fmt::format("unexpected argument '{}'", s));
    }
  }
  if (r.input.empty()) throw std::invalid_argument(fmt::format("'{}' needs an input file", r.command));
  return r;
}

double cli_number(const std::string& s, const std::string& what) {
  double v = 0;
  if (!io::parse_double(s, v) || !std::isfinite(v)) throw std::invalid_argument(fmt::format("{}: '{}' is not a number", what, s));
  return v;
}

void write_cli_file(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  granum::write_file_atomically(p, text);
}

void apply_ranges_and_priors(CalibrationProblem& pb, const std::string& range, const std::string& prior) {
  auto param = [&](const std::string& name, const std::string& option) -> Parameter& {
    const int i = pb.index_of(name);
    if (i < 0) throw std::invalid_argument(fmt::format("{}: '{}' is not a calibrated parameter", option, name));
    return pb.parameters[static_cast<std::size_t>(i)];
  };
  for (const auto& [k, v] : parse_assignments(range, "--range")) {
    const auto c = v.find(':');
    if (c == std::string::npos) throw std::invalid_argument(fmt::format("--range: '{}' is not LOW:HIGH", v));
    Parameter& p = param(k, "--range");
    p.lower = cli_number(v.substr(0, c), "--range");
    p.upper = cli_number(v.substr(c + 1), "--range");
    if (!(p.upper > p.lower)) throw std::invalid_argument(fmt::format("--range: empty range for {}", k));
  }
  for (const auto& [k, v] : parse_assignments(prior, "--prior")) {
    Parameter& p = param(k, "--prior");
    if (v == "uniform") { p.prior = PriorKind::Uniform; continue; }
    if (v.rfind("normal:", 0) != 0) throw std::invalid_argument(fmt::format("--prior: '{}' is not normal:MEAN:SD or uniform", v));
    const std::string rest = v.substr(7);
    const auto c = rest.find(':');
    if (c == std::string::npos) throw std::invalid_argument(fmt::format("--prior: '{}' is not normal:MEAN:SD", v));
    p.prior = PriorKind::Normal;
    p.mean = cli_number(rest.substr(0, c), "--prior");
    p.sd = cli_number(rest.substr(c + 1), "--prior");
    if (!(p.sd > 0)) throw std::invalid_argument("--prior: the sd must be > 0");
  }
}

PosteriorOptions posterior_options(const CliArgs& a, const CalibrationProblem& pb) {
  PosteriorOptions o;
  o.mcmc.iterations = 50000;
  if (a.has("chains")) o.mcmc.chains = static_cast<int>(cli_number(a.value("chains"), "--chains"));
  if (a.has("iterations")) o.mcmc.iterations = static_cast<int>(cli_number(a.value("iterations"), "--iterations"));
  if (a.has("thin")) o.mcmc.thin = static_cast<int>(cli_number(a.value("thin"), "--thin"));
  if (o.mcmc.thin < 1) throw std::invalid_argument("--thin: at least 1");
  if (a.has("seed")) o.mcmc.seed = static_cast<std::uint64_t>(cli_number(a.value("seed"), "--seed"));
  if (o.mcmc.chains < 2) throw std::invalid_argument("--chains: at least 2 (R-hat compares chains)");
  if (o.mcmc.iterations < 200) throw std::invalid_argument("--iterations: at least 200");
  if (a.has("axes")) {
    const std::string s = a.value("axes");
    const auto c = s.find(',');
    if (c == std::string::npos) throw std::invalid_argument("--axes: 'X,Y' (two parameter names)");
    o.fx = pb.index_of(s.substr(0, c));
    o.fy = pb.index_of(s.substr(c + 1));
    if (o.fx < 0 || o.fy < 0 || o.fx == o.fy) throw std::invalid_argument(fmt::format("--axes: '{}' must name two different parameters", s));
  }
  return o;
}

}  // namespace granum::study
