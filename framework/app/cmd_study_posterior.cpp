// `granum study posterior FIT.json --data CSV --response COL ...`: read into a uncertainty::PosteriorRequest.
#include <iostream>

#include <fmt/format.h>

#include "granum/uncertainty/posterior_data.hpp"
#include "study_commands.hpp"

namespace granum::cli {

namespace {

OptionSpec posterior_option_spec() {
  OptionSpec spec;
  spec.valued = {"data", "response", "where", "range", "prior", "fixed", "axes", "chains", "iterations", "thin", "seed",
                 "json", "svg", "samples"};
  spec.repeatable = {"candidate"};
  return spec;
}

// NAME=VALUE items; the library's reader names the option in its message.
std::vector<std::pair<std::string, std::string>> assignments(const Arguments& a, const std::string& key) {
  try {
    return uncertainty::parse_assignments(a.value(key), "--" + key);
  } catch (const std::invalid_argument& e) {
    throw ArgumentError(e.what());
  }
}

// --range A=LO:HI,...
std::vector<uncertainty::ParameterRange> parameter_ranges(const Arguments& a) {
  std::vector<uncertainty::ParameterRange> out;
  for (const auto& [k, v] : assignments(a, "range")) {
    const auto c = v.find(':');
    if (c == std::string::npos) throw ArgumentError(fmt::format("--range: '{}' is not LOW:HIGH", v));
    out.push_back({k, parse_number(v.substr(0, c), "--range"), parse_number(v.substr(c + 1), "--range")});
  }
  return out;
}

// --prior A=normal:MEAN:SD|uniform,...
std::vector<uncertainty::ParameterPrior> parameter_priors(const Arguments& a) {
  std::vector<uncertainty::ParameterPrior> out;
  for (const auto& [k, v] : assignments(a, "prior")) {
    if (v == "uniform") {
      out.push_back({k, uncertainty::PriorKind::Uniform, 0, 0});
      continue;
    }
    if (v.rfind("normal:", 0) != 0) throw ArgumentError(fmt::format("--prior: '{}' is not normal:MEAN:SD or uniform", v));
    const std::string rest = v.substr(7);
    const auto c = rest.find(':');
    if (c == std::string::npos) throw ArgumentError(fmt::format("--prior: '{}' is not normal:MEAN:SD", v));
    out.push_back({k, uncertainty::PriorKind::Normal, parse_number(rest.substr(0, c), "--prior"),
                   parse_number(rest.substr(c + 1), "--prior")});
  }
  return out;
}

// --candidate NAME=FIT.json:SD[:N]
uncertainty::CandidateRequest candidate_option(const std::string& spec) {
  const auto eq = spec.find('=');
  const auto parts = eq == std::string::npos ? std::vector<std::string>{} : split_list(spec.substr(eq + 1), ':');
  if (eq == std::string::npos || eq == 0 || parts.size() < 2 || parts.size() > 3)
    throw ArgumentError(fmt::format("--candidate: '{}' is not NAME=FIT.json:SD[:N]", spec));
  uncertainty::CandidateRequest c;
  c.name = spec.substr(0, eq);
  c.fit = parts[0];
  c.noise_sd = parse_number(parts[1], "--candidate SD");
  c.replicates = parts.size() == 3 ? static_cast<int>(parse_number(parts[2], "--candidate N")) : 1;
  if (!(c.noise_sd > 0) || c.replicates < 1) throw ArgumentError("--candidate: SD must be > 0 and N >= 1");
  return c;
}

std::optional<std::pair<std::string, std::string>> axes_option(const Arguments& a) {
  if (!a.has("axes")) return std::nullopt;
  const std::string s = a.value("axes");
  const auto c = s.find(',');
  if (c == std::string::npos) throw ArgumentError("--axes: 'X,Y' (two parameter names)");
  return std::make_pair(s.substr(0, c), s.substr(c + 1));
}

}  // namespace

uncertainty::ChainRequest chain_request(const Arguments& a) {
  uncertainty::ChainRequest c;
  if (const auto v = a.number("chains")) c.chains = static_cast<int>(*v);
  if (const auto v = a.number("iterations")) c.iterations = static_cast<int>(*v);
  if (const auto v = a.number("thin")) c.thin = static_cast<int>(*v);
  if (const auto v = a.number("seed")) c.seed = static_cast<std::uint64_t>(*v);
  return c;
}

int study_posterior(const std::vector<std::string>& args) {
  const Arguments a = Arguments::parse(args, posterior_option_spec(), "posterior");
  uncertainty::PosteriorRequest rq;
  rq.fit = study_input(a);
  rq.data = a.need("data");
  rq.response = a.need("response");
  rq.where = assignments(a, "where");
  rq.ranges = parameter_ranges(a);
  rq.priors = parameter_priors(a);
  for (const auto& [k, v] : assignments(a, "fixed")) rq.fixed.emplace_back(k, parse_number(v, "--fixed"));
  rq.axes = axes_option(a);
  rq.chain = chain_request(a);
  for (const auto& c : a.values("candidate")) rq.candidates.push_back(candidate_option(c));
  rq.json = a.value("json");
  rq.svg = a.value("svg");
  rq.samples = a.value("samples");
  uncertainty::run_posterior(rq, std::cout);
  return kOk;
}

}  // namespace granum::cli
