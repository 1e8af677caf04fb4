// Reports of a posterior: text, JSON, samples CSV, predictions of the measured conditions.
#include "granum/uncertainty/posterior_report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/io/json_file.hpp"
#include "granum/study/distributions.hpp"
#include "granum/study/random.hpp"

namespace granum::uncertainty {

using granum::io::finite_or_null;
using nlohmann::json;

std::vector<ConditionPrediction> condition_predictions(const CalibrationProblem& pb, const PosteriorResult& post,
                                                       std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  auto normal = [&] {
    double u1 = 0;
    do { u1 = study::uniform01(rng); } while (u1 <= 0);
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * study::uniform01(rng));
  };
  const double tail = 0.5 * (1 - post.level);
  std::vector<ConditionPrediction> out;
  const long n = post.samples.rows();
  const long step = std::max<long>(1, n / 20000);
  for (const auto& t : pb.terms) {
    ConditionPrediction p;
    p.name = t.name;
    p.replicates = t.data.n;
    p.measured_mean = t.data.mean;
    const double tc = t.data.known_sd ? 1.959964 : study::t_critical_two_sided(1 - post.level, t.data.df());
    p.measured_low = t.data.mean - tc * std::sqrt(t.data.var_of_mean());
    p.measured_high = t.data.mean + tc * std::sqrt(t.data.var_of_mean());
    std::vector<double> mu;
    long below = 0, count = 0;
    for (long i = 0; i < n; i += step) {
      const Eigen::VectorXd th = post.samples.row(i).transpose();
      const double f = t.predict(th);
      const double v = t.surrogate->variance(t.factors(th));
      const double m = f + std::sqrt(v) * normal();  // the true mean response, surrogate error included
      mu.push_back(m);
      // Replicated measurement mean (normal approximation of its noise) for the predictive p value.
      const double yrep = m + std::sqrt(t.data.var_of_mean()) * normal();
      below += yrep <= t.data.mean ? 1 : 0;
      ++count;
    }
    double s = 0;
    for (double m : mu) s += m;
    p.mean = s / static_cast<double>(mu.size());
    std::sort(mu.begin(), mu.end());  // after the mean: the same sum in the draws' order
    p.low = sorted_quantile(mu, tail);
    p.high = sorted_quantile(mu, 1 - tail);
    const double frac = static_cast<double>(below) / static_cast<double>(count);
    p.p_value = std::min(1.0, 2 * std::min(frac, 1 - frac));
    out.push_back(p);
  }
  return out;
}

std::string format_posterior_report(const CalibrationProblem& pb, const PosteriorResult& post) {
  std::string s = fmt::format("Posterior ({} chains x {} kept draws, acceptance {:.2f}{})\n", post.mcmc.chains.size(),
                              post.mcmc.chains.empty() ? 0 : post.mcmc.chains.front().rows(), post.mcmc.acceptance,
                              post.mcmc.restarted ? fmt::format(", {} chain(s) restarted at mid-warm-up", post.mcmc.restarted) : "");
  s += fmt::format("  {:<12} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9} {:>7} {:>8}\n", "parameter", "mean", "sd",
                   "median", fmt::format("{:g}% low", 100 * post.level), "high", "MAP", "sd/prior", "R-hat", "ESS");
  for (const auto& p : post.parameters)
    s += fmt::format("  {:<12} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.4f} {:>10.4f} {:>9.3f} {:>7.3f} {:>8.0f}\n",
                     p.name, p.mean, p.sd, p.median, p.low, p.high, p.map, p.sd_ratio, p.rhat, p.ess);
  if (pb.dims() > 1 && pb.dims() <= 12) {
    s += "  correlations:\n";
    for (int i = 0; i < pb.dims(); ++i) {
      s += fmt::format("    {:<10}", post.names[static_cast<std::size_t>(i)]);
      for (int j = 0; j <= i; ++j) s += fmt::format(" {:>6.2f}", post.correlation(i, j));
      s += "\n";
    }
  }
  if (post.hdr)
    s += fmt::format("  {:g} % highest-density region of ({}, {}): {:.1f} % of the box ({})\n", 100 * post.level,
                     post.names[static_cast<std::size_t>(post.hdr->fx)], post.names[static_cast<std::size_t>(post.hdr->fy)],
                     100 * post.hdr->area_fraction, post.hdr->exact ? "exact, grid quadrature" : "smoothed histogram of the draws");
  for (const auto& w : post.warnings) s += "  warning: " + w + "\n";
  return s;
}

std::string format_identifiability_report(const CalibrationProblem& pb, const IdentifiabilityReport& rep) {
  std::string s = "Identifiability\n";
  s += fmt::format("  {:<12} {:>9} {:>12} {:>22}  {}\n", "parameter", "sd/prior", "sensitivity", "profile 95 % interval", "verdict");
  for (const auto& p : rep.parameters)
    s += fmt::format("  {:<12} {:>9.3f} {:>12.3f} {:>22}  {}\n", p.name, p.sd_ratio, p.sensitivity_ratio,
                     fmt::format("[{:.4f}, {:.4f}]", p.profile.low, p.profile.high), p.profile.verdict);
  const auto names = pb.names();
  s += fmt::format("  identified combination (Fisher information, prior-sd units): {}\n",
                   combination_text(rep.identified_combination, names));
  if (pb.dims() > 1)
    s += fmt::format("  ridge (largest posterior spread, prior-sd units): {} ({:.0f} % of the scaled variance)\n",
                     combination_text(rep.ridge_direction, names), 100 * rep.ridge_variance_fraction);
  if (!rep.candidates.empty()) {
    s += "  candidate experiments (expected posterior sd after / now; volume = geometric mean):\n";
    for (std::size_t c = 0; c < rep.candidates.size(); ++c) {
      const auto& k = rep.candidates[c];
      std::string per;
      for (std::size_t j = 0; j < k.sd_shrink.size(); ++j)
        per += fmt::format(" {} {:.3f} (sd/prior {:.3f})", names[j], k.sd_shrink[j], k.sd_ratio[j]);
      s += fmt::format("    {}{}: volume {:.3f};{}{}\n", k.name, static_cast<int>(c) == rep.best_candidate ? " [best]" : "",
                       k.volume_shrink, per, k.min_weight_ess < 50 ? " (few effective draws: rough)" : "");
    }
    if (rep.best_candidate >= 0)
      s += fmt::format("  separating experiment: {}\n", rep.candidates[static_cast<std::size_t>(rep.best_candidate)].name);
  }
  return s;
}

std::string format_predictions(const std::vector<ConditionPrediction>& ps, double level) {
  std::string s = fmt::format("Conditions: measured mean [{:g} % t interval] vs posterior prediction [{:g} % interval]\n",
                              100 * level, 100 * level);
  for (const auto& p : ps)
    s += fmt::format("  {:<16} measured {:8.3f} [{:8.3f}, {:8.3f}] (n {})  predicted {:8.3f} [{:8.3f}, {:8.3f}]  predictive p {:.3f}{}\n",
                     p.name, p.measured_mean, p.measured_low, p.measured_high, p.replicates, p.mean, p.low, p.high,
                     p.p_value, p.p_value < 0.05 ? "  MISFIT" : "");
  return s;
}

json posterior_to_json(const CalibrationProblem& pb, const PosteriorResult& post) {
  json j;
  j["method"] = "adaptive random-walk Metropolis (Haario et al. 2001), proposal adapted in warm-up only";
  j["likelihood"] = "Student-t of the measured mean (sigma unknown, reference prior) with the surrogate prediction variance, Welch-Satterthwaite df";
  j["chains"] = post.mcmc.chains.size();
  j["kept_per_chain"] = post.mcmc.chains.empty() ? 0 : post.mcmc.chains.front().rows();
  j["acceptance"] = post.mcmc.acceptance;
  j["restarted_chains"] = post.mcmc.restarted;
  j["level"] = post.level;
  j["parameters"] = json::array();
  for (std::size_t i = 0; i < post.parameters.size(); ++i) {
    const auto& p = post.parameters[i];
    const auto& par = pb.parameters[i];
    j["parameters"].push_back({{"name", p.name}, {"mean", p.mean}, {"sd", p.sd}, {"median", p.median}, {"low", p.low},
                               {"high", p.high}, {"map", p.map}, {"prior_sd", p.prior_sd}, {"sd_ratio", p.sd_ratio},
                               {"rhat", finite_or_null(p.rhat)}, {"ess", finite_or_null(p.ess)},
                               {"prior", par.prior == PriorKind::Uniform ? json{{"kind", "uniform"}, {"lower", par.lower}, {"upper", par.upper}}
                                                                         : json{{"kind", "normal"}, {"mean", par.mean}, {"sd", par.sd}, {"lower", par.lower}, {"upper", par.upper}}}});
  }
  j["correlation"] = json::array();
  for (long r = 0; r < post.correlation.rows(); ++r) {
    json row = json::array();
    for (long c = 0; c < post.correlation.cols(); ++c) row.push_back(post.correlation(r, c));
    j["correlation"].push_back(row);
  }
  j["map_log_posterior"] = post.map_log_posterior;
  if (post.hdr) {
    const HdrGrid& h = *post.hdr;
    j["hdr"] = {{"x", post.names[static_cast<std::size_t>(h.fx)]}, {"y", post.names[static_cast<std::size_t>(h.fy)]},
                {"level", h.level}, {"exact", h.exact}, {"threshold", h.threshold}, {"area_fraction", h.area_fraction},
                {"grid", h.xs.size()},
                {"x_nodes", std::vector<double>(h.xs.data(), h.xs.data() + h.xs.size())},
                {"y_nodes", std::vector<double>(h.ys.data(), h.ys.data() + h.ys.size())}};
    // The region as a mask, one string per x node ('1' = inside), compact and exact to the grid.
    json mask = json::array();
    for (long i = 0; i < h.density.rows(); ++i) {
      std::string row;
      for (long k = 0; k < h.density.cols(); ++k) row += h.density(i, k) >= h.threshold ? '1' : '0';
      mask.push_back(row);
    }
    j["hdr"]["inside"] = mask;
  }
  j["warnings"] = post.warnings;
  return j;
}

json identifiability_to_json(const CalibrationProblem& pb, const IdentifiabilityReport& rep) {
  json j;
  const auto names = pb.names();
  j["parameters"] = json::array();
  for (const auto& p : rep.parameters)
    j["parameters"].push_back({{"name", p.name}, {"sd_ratio", p.sd_ratio}, {"sensitivity", p.sensitivity},
                               {"sensitivity_ratio", p.sensitivity_ratio}, {"identified", p.identified},
                               {"verdict", p.profile.verdict},
                               {"profile", {{"values", p.profile.values}, {"deviance", p.profile.deviance},
                                            {"threshold", p.profile.threshold}, {"low", p.profile.low}, {"high", p.profile.high}}}});
  auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  j["fisher_eigenvalues"] = vec(rep.fisher_eigenvalues);
  j["identified_combination"] = {{"coefficients", vec(rep.identified_combination)}, {"text", combination_text(rep.identified_combination, names)}};
  j["ridge_direction"] = {{"coefficients", vec(rep.ridge_direction)}, {"text", combination_text(rep.ridge_direction, names)},
                          {"variance_fraction", rep.ridge_variance_fraction}};
  j["units"] = "prior standard deviations";
  j["candidates"] = json::array();
  for (const auto& c : rep.candidates)
    j["candidates"].push_back({{"name", c.name}, {"sd_shrink", c.sd_shrink}, {"sd_ratio", c.sd_ratio},
                               {"volume_shrink", c.volume_shrink}, {"min_weight_ess", c.min_weight_ess}});
  j["separating_experiment"] = rep.best_candidate >= 0 ? json(rep.candidates[static_cast<std::size_t>(rep.best_candidate)].name) : json(nullptr);
  return j;
}

json band_to_json(const CalibrationProblem& pb, const SolutionBand& b) {
  const auto names = pb.names();
  const std::string x = names[static_cast<std::size_t>(b.fx)], y = names[static_cast<std::size_t>(b.fy)];
  json j{{"condition", b.term}, {"target", b.target}, {"length", b.length}, {"thickness_min", b.thickness_min},
         {"thickness_median", b.thickness_median}, {"thickness_max", b.thickness_max},
         {"ranges", {{x, {b.range_min(0), b.range_max(0)}}, {y, {b.range_min(1), b.range_max(1)}}}}};
  j["points"] = json::array();
  for (std::size_t i = 0; i < b.points.size(); ++i)
    j["points"].push_back({{x, b.points[i](0)}, {y, b.points[i](1)}, {"thickness", finite_or_null(b.thickness[i])}});
  return j;
}

json predictions_to_json(const std::vector<ConditionPrediction>& ps) {
  json j = json::array();
  for (const auto& p : ps)
    j.push_back({{"condition", p.name}, {"replicates", p.replicates}, {"measured_mean", p.measured_mean},
                 {"measured_low", p.measured_low}, {"measured_high", p.measured_high}, {"predicted_mean", p.mean},
                 {"predicted_low", p.low}, {"predicted_high", p.high}, {"predictive_p", p.p_value}});
  return j;
}

std::string samples_csv(const CalibrationProblem& pb, const PosteriorResult& post) {
  std::string s = "chain,draw";
  for (const auto& n : pb.names()) s += "," + n;
  s += ",log_posterior\n";
  for (std::size_t c = 0; c < post.mcmc.chains.size(); ++c) {
    const auto& ch = post.mcmc.chains[c];
    for (long i = 0; i < ch.rows(); ++i) {
      s += fmt::format("{},{}", c + 1, i + 1);
      for (long j = 0; j < ch.cols(); ++j) s += fmt::format(",{:.10g}", ch(i, j));
      s += fmt::format(",{:.10g}\n", post.mcmc.log_density[c](i));
    }
  }
  return s;
}

}  // namespace granum::uncertainty
