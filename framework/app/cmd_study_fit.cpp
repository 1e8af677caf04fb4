// `granum study fit DATA.csv --factors A,B --response COL ...`: the arguments read into a study::FitRequest.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "granum/study/fit_workflow.hpp"
#include "study_commands.hpp"

namespace granum::cli {

namespace {

OptionSpec fit_options() {
  OptionSpec spec;
  spec.valued = {"factors", "response", "model", "coded-low", "coded-high", "replicates", "json", "csv", "plot-dir",
                 "name", "average-by", "confirm-runs"};
  spec.flags = {"average"};
  spec.repeatable = {"predict"};
  return spec;
}

std::vector<std::string> factor_names(const Arguments& a) {
  const auto factors = split_list(a.need("factors"));
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (factors[i].empty()) throw ArgumentError("--factors: empty factor name");
    for (std::size_t j = 0; j < i; ++j)
      if (factors[j] == factors[i]) throw ArgumentError(fmt::format("--factors: '{}' is given twice", factors[i]));
  }
  return factors;
}

// --predict A=0.3,B=0.2: every factor once, numbers only (actual units).
Eigen::VectorXd prediction_point(const std::string& s, const std::vector<std::string>& factors) {
  const auto m = key_values(s, "predict");
  check_factor_keys(m, factors, "predict");
  Eigen::VectorXd x(static_cast<long>(factors.size()));
  for (std::size_t f = 0; f < factors.size(); ++f) {
    if (!m.count(factors[f])) throw ArgumentError(fmt::format("--predict '{}' needs a value for factor {}", s, factors[f]));
    x(static_cast<long>(f)) = parse_number(m.at(factors[f]), "--predict " + factors[f]);
  }
  return x;
}

int confirm_run_count(const Arguments& a) {
  const auto m = a.number("confirm-runs");
  if (!m) return 1;
  if (!(*m >= 1 && *m == std::floor(*m) && *m < 1e9)) throw ArgumentError("--confirm-runs must be a whole number >= 1");
  return static_cast<int>(*m);
}

// --coded-low A=0.15 --coded-high A=0.45: both for a factor, or neither (its coding is then detected).
std::map<std::string, std::pair<double, double>> explicit_coding(const Arguments& a, const std::vector<std::string>& factors) {
  std::map<std::string, std::string> lo, hi;
  if (a.has("coded-low")) lo = key_values(a.value("coded-low"), "coded-low");
  if (a.has("coded-high")) hi = key_values(a.value("coded-high"), "coded-high");
  check_factor_keys(lo, factors, "coded-low");
  check_factor_keys(hi, factors, "coded-high");
  std::map<std::string, std::pair<double, double>> coded;
  for (const auto& f : factors) {
    if (lo.count(f) != hi.count(f)) throw ArgumentError(fmt::format("factor '{}' needs both --coded-low and --coded-high", f));
    if (lo.count(f)) coded[f] = {parse_number(lo[f], "--coded-low"), parse_number(hi[f], "--coded-high")};
  }
  return coded;
}

study::ReplicateColumns replicate_columns(const Arguments& a) {
  const std::string mode = a.value_or("replicates", "mean");
  if (mode == "mean") return study::ReplicateColumns::Mean;
  if (mode == "all") return study::ReplicateColumns::All;
  throw ArgumentError("--replicates must be 'mean' or 'all'");
}

study::FitRequest fit_request(const Arguments& a) {
  study::FitRequest rq;
  rq.data = study_input(a);
  rq.factors = factor_names(a);
  rq.responses = split_list(a.need("response"));
  rq.replicates = replicate_columns(a);
  for (const auto& p : a.values("predict")) rq.predict_at.push_back(prediction_point(p, rq.factors));
  rq.confirm_runs = confirm_run_count(a);
  rq.average_by = a.value("average-by");
  rq.average = a.has("average");
  rq.coded = explicit_coding(a, rq.factors);
  rq.model = a.value_or("model", "quadratic");
  rq.name = a.value("name");
  rq.json = a.value("json");
  rq.csv = a.value("csv");
  rq.plot_dir = a.value("plot-dir");
  return rq;
}

}  // namespace

int study_fit(const std::vector<std::string>& args) {
  study::run_fit(fit_request(Arguments::parse(args, fit_options(), "fit")), std::cout, std::cerr);
  return kOk;
}

}  // namespace granum::cli
