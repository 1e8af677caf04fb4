// The loop of the simulation-backed trace (docs/trace.md, "Simulation-backed trace"):
//   1. runs at the start point, one finite-difference step per declared parameter, one probe per candidate;
//   2. calibrate the declared parameters on the linearised model; residual vs measurement + simulation noise;
//   3. per candidate: projected signature, match, joint refit, nested test, BIC/AIC, LOO, confounding, pairs that
//      these conditions cannot tell apart (and the condition that would);
//   4. the candidates in BIC order through the gates both traces apply (decision.hpp: significant after Holm with a
//      lower BIC, not confounded, not ambiguous, a lower leave-one-condition-out error), then the strength's range:
//      the first that passes is added; then confirm before and after by running the calibrated scenarios.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "granum/diagnostics.hpp"
#include "granum/study/distributions.hpp"
#include "trace/decision.hpp"
#include "trace/robust_internal.hpp"
#include "trace/sim_runs.hpp"

namespace granum::trace {

using namespace sim;

namespace {

struct Setup {
  std::vector<std::map<std::string, std::string>> values;  // measured first, then probe conditions
  std::vector<std::vector<std::string>> sets;
  Eigen::Index measured = 0;
};

Setup conditions_of(const SimTraceSpec& spec, const Measured& m) {
  Setup s;
  s.values = m.values;
  s.measured = static_cast<Eigen::Index>(m.values.size());
  for (const auto& p : spec.probe_conditions)
    if (std::find(s.values.begin(), s.values.end(), p) == s.values.end()) s.values.push_back(p);
  for (const auto& v : s.values) s.sets.push_back(condition_sets(spec, v));
  return s;
}

std::vector<std::string> parameter_sets(const SimTraceSpec& spec, const std::vector<double>& theta) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) out.push_back(number_set(spec.parameters[k].key, theta[k]));
  return out;
}

RunVariant candidate_variant(const SimTraceSpec& spec, const std::vector<double>& theta, const SimCandidate& c,
                          double strength, const std::string& label) {
  RunVariant v{label, parameter_sets(spec, theta)};
  v.sets.insert(v.sets.end(), c.sets.begin(), c.sets.end());
  if (!c.is_switch) v.sets.push_back(number_set(c.key, strength));  // an alternative is on in full, or off
  return v;
}

Problem problem_of(const Measured& m, const Eigen::VectorXd& m0, const Noise& noise, int R) {
  Problem p;
  const Eigen::Index C = static_cast<Eigen::Index>(m.y.size());
  p.ybar.resize(C);
  p.n.resize(C);
  p.m0 = m0.head(C);
  p.R = R;
  p.obs = m.y;
  double ss = 0;
  for (Eigen::Index c = 0; c < C; ++c) {
    const auto& y = m.y[static_cast<std::size_t>(c)];
    double mean = 0;
    for (double v : y) mean += v;
    mean /= static_cast<double>(y.size());
    p.ybar(c) = mean;
    p.n(c) = static_cast<double>(y.size());
    for (double v : y) ss += (v - mean) * (v - mean);
    p.dfe += static_cast<double>(y.size() - 1);
    p.nobs += static_cast<int>(y.size());
  }
  p.s2e = p.dfe > 0 ? ss / p.dfe : 0;
  p.dfm = noise.df;
  p.s2m = noise.df > 0 ? noise.ss / noise.df : 0;
  return p;
}

Eigen::VectorXd column_weights(const Problem& p) { return residual_variance(p).cwiseInverse(); }

double wcos(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w) {
  const double na = std::sqrt(wdot(a, a, w)), nb = std::sqrt(wdot(b, b, w));
  return na > 0 && nb > 0 ? wdot(a, b, w) / (na * nb) : 0;
}

// The linearised problem with an alternative switched on: its signature (probe - off = 1) added to the start runs.
Problem switched_on(const Problem& p, const Eigen::VectorXd& g) {
  Problem on = p;
  on.m0 += g.head(p.m0.size());
  return on;
}

// Evaluates one candidate against the declared fit (everything but the ranking and Holm).
// The declared columns plus candidate j's signature, with their ranges.
Columns with_candidate(const Columns& declared, const Eigen::VectorXd& g, const SimCandidate& c) {
  const Eigen::Index P = declared.D.cols();
  Columns X{Eigen::MatrixXd(declared.D.rows(), P + 1), Eigen::VectorXd(P + 1), Eigen::VectorXd(P + 1)};
  X.D << declared.D, g;
  X.lo << declared.lo, c.low - c.off;
  X.hi << declared.hi, c.high - c.off;
  return X;
}

SimCandidateResult evaluate(const SimTraceSpec& spec, std::size_t j, const Problem& p, const Columns& Jx,
                            const Eigen::VectorXd& g, const Fit& declared) {
  const Eigen::MatrixXd& J = Jx.D;
  const auto& c = spec.candidates[j];
  SimCandidateResult r;
  r.name = c.name;
  r.is_switch = c.is_switch;
  const Eigen::VectorXd w = column_weights(p);
  const Eigen::VectorXd gt = project_out(g, J, w);
  const double gnorm2 = wdot(g, g, w), gtnorm2 = wdot(gt, gt, w);
  // A signature within noise of zero everywhere: switching the effect on changes nothing these data see.
  if (gnorm2 * (c.probe - c.off) * (c.probe - c.off) < 1e-12 * (1 + wdot(p.ybar, p.ybar, w))) {
    r.status = "no effect at any measured condition";
    return r;
  }
  r.vif = gtnorm2 > 0 ? gnorm2 / gtnorm2 : INFINITY;
  double best = -1;
  for (Eigen::Index k = 0; k < J.cols(); ++k) {
    const double cs = std::abs(wcos(g, J.col(k), w));
    if (cs > best) {
      best = cs;
      r.closest_parameter = spec.parameters[static_cast<std::size_t>(k)].name;
    }
  }
  r.match = wcos(gt, p.ybar - declared.pred, w);
  const Columns X = with_candidate(Jx, g, c);
  const Fit f = fit(p, X, std::vector<bool>(static_cast<std::size_t>(p.ybar.size()), true));
  if (!f.ok) {
    r.status = "not estimable with the declared parameters on these conditions";
    return r;
  }
  r.evaluated = true;
  const Eigen::Index q = X.D.cols() - 1;
  r.strength = c.off + f.beta(q);
  // The signature is itself a difference of run means (probe - start, each of R runs): its noise makes the fitted
  // strength uncertain beyond the fit's own se (errors in variables), most where the signature is small against the
  // simulation noise. To first order, d(beta) = -beta <g~, dg>_w / <g~, g~>_w with Var(dg_c) = 2 s2m / (R dprobe^2).
  const double dprobe = c.probe - c.off;
  const double var_g = 2 * p.s2m / (p.R * dprobe * dprobe);
  const double w2g2 = (w.array().square() * gt.array().square()).sum();
  const double var_signature = gtnorm2 > 0 ? f.beta(q) * f.beta(q) * var_g * w2g2 / (gtnorm2 * gtnorm2) : 0;
  r.strength_se = std::sqrt(f.se(q) * f.se(q) + var_signature);
  const double tc = study::t_critical_two_sided(1 - 0.95, std::max(1.0, f.df2));
  r.ci_low = r.strength - tc * r.strength_se;
  r.ci_high = r.strength + tc * r.strength_se;
  const double dchi2 = declared.chi2 - f.chi2;
  r.f = std::max(0.0, dchi2);
  r.p_value = study::f_pvalue(r.f, 1, std::max(1.0, f.df2));
  r.delta_aic = -dchi2 + 2;
  r.delta_bic = -dchi2 + std::log(static_cast<double>(p.nobs));
  const SimError e = linearised_error(p, X, f);
  r.loo_rmse = e.loo_rmse;
  r.loo_estimable = e.loo_estimable;
  for (Eigen::Index k = 0; k < J.cols(); ++k)
    r.parameters.push_back(spec.parameters[static_cast<std::size_t>(k)].start + f.beta(k));
  if (c.is_switch) {
    // An alternative cannot be scaled: its evidence is the declared model with the alternative on (m0 + g), the
    // declared parameters refitted, against the declared model; counted as one parameter (the choice), as a
    // strength would be. The free share above must agree with 1.
    const Problem with_on = switched_on(p, g);
    const Fit on = fit(with_on, Jx, std::vector<bool>(static_cast<std::size_t>(p.ybar.size()), true));
    if (!on.ok) {
      r.evaluated = false;
      r.status = "not estimable with the declared parameters on these conditions";
      return r;
    }
    const double dchi2_on = declared.chi2 - on.chi2;
    r.delta_aic = -dchi2_on + 2;
    r.delta_bic = -dchi2_on + std::log(static_cast<double>(p.nobs));
    const SimError e_on = linearised_error(with_on, Jx, on);
    r.loo_rmse = e_on.loo_rmse;
    r.loo_estimable = e_on.loo_estimable;
    r.parameters.clear();
    for (Eigen::Index k = 0; k < J.cols(); ++k)
      r.parameters.push_back(spec.parameters[static_cast<std::size_t>(k)].start + on.beta(k));
  }
  if (f.at_bound[static_cast<std::size_t>(q)])
    r.status = fmt::format("the fit wants the strength beyond its physical range [{:g}, {:g}]: held at {:.4g}", c.low,
                           c.high, r.strength);
  else if (r.vif >= spec.vif_limit) r.status = fmt::format("confounded with declared parameter {} (VIF {:.3g})", r.closest_parameter, r.vif);
  else if (c.is_switch && !(r.ci_low <= 1 && 1 <= r.ci_high))
    r.status = fmt::format("the data ask for {:.3g} times the alternative's effect (95 % [{:.3g}, {:.3g}]); an "
                           "alternative is all or nothing", r.strength, r.ci_low, r.ci_high);
  return r;
}

// Pairs of candidates whose projected signatures are near-collinear on the measured conditions.
std::vector<SimPair> collinear_pairs(const SimTraceSpec& spec, const Problem& p, const Eigen::MatrixXd& J,
                                     const Eigen::MatrixXd& G_all, const std::vector<SimCandidateResult>& res,
                                     const Setup& setup) {
  std::vector<SimPair> out;
  const Eigen::VectorXd w = column_weights(p);
  const Eigen::Index C = p.ybar.size();
  for (std::size_t a = 0; a < res.size(); ++a)
    for (std::size_t b = a + 1; b < res.size(); ++b) {
      if (!res[a].evaluated || !res[b].evaluated) continue;
      const Eigen::VectorXd ga = project_out(G_all.col(static_cast<Eigen::Index>(a)).head(C), J, w);
      const Eigen::VectorXd gb = project_out(G_all.col(static_cast<Eigen::Index>(b)).head(C), J, w);
      const double cs = wcos(ga, gb, w);
      if (std::abs(cs) < spec.collinear_cos) continue;
      SimPair pr;
      pr.a = res[a].name;
      pr.b = res[b].name;
      pr.cos = cs;
      // Where do their fitted effects differ most, in units of the prediction noise of that difference?
      const double da = res[a].strength - spec.candidates[a].off, db = res[b].strength - spec.candidates[b].off;
      const double ta = da / (spec.candidates[a].probe - spec.candidates[a].off);
      const double tb = db / (spec.candidates[b].probe - spec.candidates[b].off);
      const double sd = std::sqrt(p.s2m / p.R * (ta * ta + tb * tb + (ta - tb) * (ta - tb)));
      double best_z = -1;
      for (Eigen::Index c = 0; c < G_all.rows(); ++c) {
        const double diff = std::abs(G_all(c, static_cast<Eigen::Index>(a)) * da - G_all(c, static_cast<Eigen::Index>(b)) * db);
        const double z = sd > 0 ? diff / sd : (diff > 0 ? INFINITY : 0);
        if (z > best_z) {
          best_z = z;
          pr.separation = diff;
          pr.separation_z = z;
          pr.separating_condition = condition_label(setup.values[static_cast<std::size_t>(c)]);
          pr.separated_by_measured = c < C;
        }
      }
      if (pr.separation_z >= 2 && !pr.separated_by_measured)
        pr.advice = fmt::format("measure {}: at their fitted strengths the two predictions differ there by {:.3g} "
                                "({:.1f} noise sd of the simulated difference)",
                                pr.separating_condition, pr.separation, pr.separation_z);
      else
        pr.advice = "no measured or probe condition separates them: add a [[probe_conditions]] where one acts and "
                    "the other does not, and measure it";
      out.push_back(pr);
    }
  return out;
}

// Step 4: which candidate, if any, is added (sets res.decision, and res.added with its strength when one is): the
// candidates in rank order (`ranked`: evaluated by BIC, then the rest), each through the gates both traces apply
// (decision.hpp); the first that passes them is added.
void decide(const SimTraceSpec& spec, const std::vector<SimCandidateResult>& ranked, SimTraceResult& res) {
  const std::size_t evaluated = static_cast<std::size_t>(
      std::count_if(ranked.begin(), ranked.end(), [](const SimCandidateResult& r) { return r.evaluated; }));
  auto evidence_of = [&](const SimCandidateResult& b) {
    detail::GateEvidence e;
    e.name = b.name;
    e.p_value = b.p_value;
    e.p_adjusted = b.p_holm;
    e.family = evaluated;
    e.delta_bic = b.delta_bic;
    if (b.vif >= spec.vif_limit)
      e.confounded = fmt::format("its signature is that of declared parameter {} (VIF {:.3g})", b.closest_parameter, b.vif);
    // A rival these conditions cannot tell apart, and which explains the residual as well: their BIC difference is
    // noise, not evidence, so neither is attributed.
    for (const auto& pr : res.not_separable) {
      const std::string other = pr.a == b.name ? pr.b : (pr.b == b.name ? pr.a : "");
      if (other.empty()) continue;
      for (const auto& r : ranked)
        if (r.name == other && r.evaluated && r.status == "ok" &&
            detail::has_evidence(r.p_holm, r.delta_bic, spec.alpha))
          e.rival = other + " (" + pr.advice + ")";
    }
    const bool before_estimable = res.error_before_linearised.loo_estimable;
    e.loo = b.loo_estimable && before_estimable ? b.loo_rmse : NAN;
    e.loo_before = res.error_before_linearised.loo_rmse;
    e.loo_estimable = b.loo_estimable && before_estimable;
    return e;
  };

  const auto& lof = res.residual_before_linearised;
  if (!lof.testable) {
    res.decision = "Residual not testable (" + lof.message + "): nothing added.";
    return;
  }
  if (!lof.significant) {
    res.decision = fmt::format("The residual is within measurement and simulation noise (lack of fit F = {:.3g}, "
                               "p = {:.3g}): nothing added.", lof.f, lof.p_value);
    return;
  }
  const detail::Decision d = detail::first_accepted(evaluated, [&](std::size_t i) {
    const SimCandidateResult& c = ranked[i];
    const detail::GateEvidence e = evidence_of(c);
    std::string why = detail::evidence_refusal(e, spec.alpha);
    if (why.empty()) why = detail::attribution_refusal(e);
    // The back end's own check: a strength held at its physical bound, or an alternative whose share of its
    // effect excludes 1 (set when the candidate was evaluated).
    if (why.empty() && c.status != "ok") why = c.name + ": " + c.status;
    return why;
  });
  if (!d.chosen) {
    res.decision = detail::nothing_added(fmt::format("Significant residual (p = {:.3g})", lof.p_value), d);
    return;
  }
  const auto& b = ranked[*d.chosen];
  res.added = b.name;
  res.added_is_switch = b.is_switch;
  res.added_strength = b.is_switch ? 1.0 : b.strength;
  res.added_ci_low = b.ci_low;
  res.added_ci_high = b.ci_high;
  res.theta_after = b.parameters;
}

// Step 5: the calibrated scenario run again before, and after with the added effect (clamped to the ranges).
void confirm_by_runs(const SimTraceSpec& spec, Runner& runner, const Setup& setup, const Problem& p,
                     std::size_t added_j, SimTraceResult& res) {
  const std::size_t P = spec.parameters.size();
  const Eigen::Index C = setup.measured, Call = static_cast<Eigen::Index>(setup.values.size());
  std::vector<double> tb = res.theta_before, ta = res.theta_after;
  for (std::size_t k = 0; k < P; ++k) {
    const auto& prm = spec.parameters[k];
    if (tb[k] < prm.low || tb[k] > prm.high)
      res.notes.push_back(fmt::format("calibrated {} = {:.4g} lies outside its range [{:g}, {:g}]; the "
                                      "confirmation runs use the nearest bound", prm.name, tb[k], prm.low, prm.high));
    tb[k] = std::clamp(tb[k], prm.low, prm.high);
    ta[k] = std::clamp(ta[k], prm.low, prm.high);
  }
  std::vector<RunVariant> confirm{{"calibrated", parameter_sets(spec, tb)}};
  if (res.added) {
    const auto& c = spec.candidates[added_j];
    confirm.push_back(candidate_variant(spec, ta, c, std::clamp(res.added_strength, c.low, c.high), "calibrated + " + c.name));
  }
  const Eigen::MatrixXd S = runner.means(setup.sets, confirm, nullptr);
  for (Eigen::Index c = 0; c < Call; ++c) {
    res.conditions[static_cast<std::size_t>(c)].sim_before = S(c, 0);
    res.conditions[static_cast<std::size_t>(c)].sim_after = res.added ? S(c, 1) : S(c, 0);
  }
  res.error_before = simulated_error(p, S.col(0).head(C), res.error_before_linearised);
  res.residual_before = simulated_residual_test(p, S.col(0).head(C), static_cast<int>(P), spec.alpha);
  const Eigen::Index last = S.cols() - 1;
  res.error_after = simulated_error(p, S.col(last).head(C), res.error_after_linearised);
  res.residual_after = simulated_residual_test(p, S.col(last).head(C), static_cast<int>(P) + (res.added ? 1 : 0), spec.alpha);
  res.confirmed = !res.added || res.error_after.rmse < res.error_before.rmse;
}

}  // namespace

SimTraceResult run_simulation_trace(const SimTraceSpec& spec, const SimTraceOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SimTraceResult res;
  res.response = spec.response;
  res.replicates = spec.replicates;
  const Measured meas = read_measured(spec);
  const Setup setup = conditions_of(spec, meas);
  const Eigen::Index C = setup.measured, Call = static_cast<Eigen::Index>(setup.values.size());
  const std::size_t P = spec.parameters.size(), K = spec.candidates.size();
  for (const auto& c : spec.candidates) res.candidate_names.push_back(c.name);
  for (const auto& prm : spec.parameters) {
    res.parameter_names.push_back(prm.name);
    res.theta_start.push_back(prm.start);
  }

  // 1. Runs at the start point, the finite-difference steps and the candidate probes.
  std::vector<RunVariant> variants{{"start", parameter_sets(spec, res.theta_start)}};
  for (std::size_t k = 0; k < P; ++k) {
    auto th = res.theta_start;
    th[k] += spec.parameters[k].step;
    variants.push_back({"step " + spec.parameters[k].name, parameter_sets(spec, th)});
  }
  for (const auto& c : spec.candidates)
    variants.push_back(candidate_variant(spec, res.theta_start, c, c.probe, "candidate " + c.name));
  Runner runner(spec, options);
  Noise noise;
  const Eigen::MatrixXd M = runner.means(setup.sets, variants, &noise);

  Eigen::MatrixXd J_all(Call, static_cast<Eigen::Index>(P)), G_all(Call, static_cast<Eigen::Index>(K));
  for (std::size_t k = 0; k < P; ++k) {
    J_all.col(static_cast<Eigen::Index>(k)) = (M.col(static_cast<Eigen::Index>(1 + k)) - M.col(0)) / spec.parameters[k].step;
  }
  for (std::size_t j = 0; j < K; ++j)
    G_all.col(static_cast<Eigen::Index>(j)) =
        (M.col(static_cast<Eigen::Index>(1 + P + j)) - M.col(0)) / (spec.candidates[j].probe - spec.candidates[j].off);

  const Problem p = problem_of(meas, M.col(0), noise, spec.replicates);
  res.observations = p.nobs;
  res.measured_conditions = static_cast<int>(C);
  res.pure_error_sd = std::sqrt(p.s2e);
  res.df_pure_error = p.dfe;
  res.model_noise_sd = std::sqrt(p.s2m);
  res.df_model_noise = p.dfm;
  if (spec.replicates < 2)
    res.notes.push_back("replicates = 1: the simulations' run-to-run noise is not estimated and counts as zero, so "
                        "the residual test treats the model as exact");
  const Eigen::MatrixXd J = J_all.topRows(C);
  Columns Jx{J, Eigen::VectorXd(static_cast<Eigen::Index>(P)), Eigen::VectorXd(static_cast<Eigen::Index>(P))};
  for (std::size_t k = 0; k < P; ++k) {
    Jx.lo(static_cast<Eigen::Index>(k)) = spec.parameters[k].low - spec.parameters[k].start;
    Jx.hi(static_cast<Eigen::Index>(k)) = spec.parameters[k].high - spec.parameters[k].start;
  }

  // 2. Calibrate the declared parameters; residual against noise.
  const std::vector<bool> all(static_cast<std::size_t>(C), true);
  const Fit declared = fit(p, Jx, all);
  if (!declared.ok)
    throw ConfigError(SourceLocation{spec.file.string(), 0, 0}, "model.parameters",
                      "the declared parameters are not identifiable on the measured conditions (their finite-"
                      "difference columns are collinear or fewer conditions than parameters)");
  for (std::size_t k = 0; k < P; ++k) {
    res.theta_before.push_back(spec.parameters[k].start + declared.beta(static_cast<Eigen::Index>(k)));
    res.theta_before_se.push_back(declared.se(static_cast<Eigen::Index>(k)));
    if (declared.at_bound[k])
      res.notes.push_back(fmt::format("the data pull {} beyond its range [{:g}, {:g}]: it is held at {:g} (the "
                                      "declared model cannot reach the data there)", spec.parameters[k].name,
                                      spec.parameters[k].low, spec.parameters[k].high, res.theta_before.back()));
  }
  res.residual_before_linearised = residual_test(p, declared, static_cast<int>(P), spec.alpha, "linearised");
  res.error_before_linearised = linearised_error(p, Jx, declared);
  for (Eigen::Index c = 0; c < Call; ++c) {
    SimCondition sc;
    sc.values = setup.values[static_cast<std::size_t>(c)];
    sc.label = condition_label(sc.values);
    sc.measured = c < C;
    if (sc.measured) {
      sc.n = static_cast<int>(p.n(c));
      sc.mean = p.ybar(c);
      double ss = 0;
      for (double y : p.obs[static_cast<std::size_t>(c)]) ss += (y - sc.mean) * (y - sc.mean);
      sc.sd = sc.n > 1 ? std::sqrt(ss / (sc.n - 1)) : NAN;
    } else {
      sc.mean = sc.sd = NAN;
    }
    sc.model_base = M(c, 0);
    for (std::size_t k = 0; k < P; ++k) sc.jacobian.push_back(J_all(c, static_cast<Eigen::Index>(k)));
    for (std::size_t j = 0; j < K; ++j) sc.signature.push_back(G_all(c, static_cast<Eigen::Index>(j)));
    sc.pred_before = M(c, 0) + (J_all.row(c) * declared.beta)(0);
    sc.pred_after = sc.pred_before;
    sc.sim_before = sc.sim_after = NAN;
    res.conditions.push_back(sc);
  }

  // 3. Candidates (evaluated whatever the residual test says, so the report can show them; added only below).
  std::vector<SimCandidateResult> cand;
  for (std::size_t j = 0; j < K; ++j)
    cand.push_back(evaluate(spec, j, p, Jx, G_all.col(static_cast<Eigen::Index>(j)).head(C), declared));
  {
    std::vector<double> pv;
    std::vector<std::size_t> idx;
    for (std::size_t j = 0; j < K; ++j)
      if (cand[j].evaluated) {
        pv.push_back(cand[j].p_value);
        idx.push_back(j);
      }
    const auto adj = detail::holm_adjust(pv);
    for (std::size_t i = 0; i < idx.size(); ++i) cand[idx[i]].p_holm = adj[i];
  }
  res.not_separable = collinear_pairs(spec, p, J, G_all, cand, setup);

  // The ranking: evaluated by BIC, then the rest; the decision takes the candidates in this order.
  std::stable_sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) {
    if (a.evaluated != b.evaluated) return a.evaluated;
    return a.evaluated && a.delta_bic < b.delta_bic;
  });
  int rank = 0;
  for (auto& r : cand)
    if (r.evaluated) r.rank = ++rank;
  decide(spec, cand, res);
  res.ranking = cand;

  std::size_t added_j = K;
  for (std::size_t j = 0; j < K; ++j)
    if (res.added && spec.candidates[j].name == *res.added) added_j = j;
  if (res.added && spec.candidates[added_j].is_switch) {
    const auto& c = spec.candidates[added_j];
    const Eigen::VectorXd g = G_all.col(static_cast<Eigen::Index>(added_j));
    const Problem on = switched_on(p, g);
    const Fit after = fit(on, Jx, all);
    res.error_after_linearised = linearised_error(on, Jx, after);
    for (Eigen::Index cc = 0; cc < Call; ++cc)
      res.conditions[static_cast<std::size_t>(cc)].pred_after = M(cc, 0) + g(cc) + J_all.row(cc).dot(after.beta);
    res.decision = fmt::format("Significant residual (p = {:.3g}); added the alternative {} (all or nothing; the data "
                               "ask for {:.3g} of its effect, 95 % [{:.3g}, {:.3g}]).",
                               res.residual_before_linearised.p_value, c.name,
                               std::find_if(cand.begin(), cand.end(), [&](const auto& r) { return r.name == c.name; })->strength,
                               res.added_ci_low, res.added_ci_high);
  } else if (res.added) {
    const auto& c = spec.candidates[added_j];
    const Columns X = with_candidate(Jx, G_all.col(static_cast<Eigen::Index>(added_j)).head(C), c);
    const Fit after = fit(p, X, all);
    res.error_after_linearised = linearised_error(p, X, after);
    for (Eigen::Index cc = 0; cc < Call; ++cc) {
      Eigen::VectorXd row(static_cast<Eigen::Index>(P) + 1);
      row << J_all.row(cc).transpose(), G_all(cc, static_cast<Eigen::Index>(added_j));
      res.conditions[static_cast<std::size_t>(cc)].pred_after = M(cc, 0) + row.dot(after.beta);
    }
    res.decision = fmt::format("Significant residual (p = {:.3g}); added {} at strength {:.4g} (95 % [{:.4g}, {:.4g}]).",
                               res.residual_before_linearised.p_value, c.name, res.added_strength, res.added_ci_low,
                               res.added_ci_high);
  } else {
    res.error_after_linearised = res.error_before_linearised;
    res.theta_after = res.theta_before;
  }
  res.error_before = res.error_before_linearised;
  res.error_after = res.error_after_linearised;
  res.residual_before = res.residual_before_linearised;
  res.residual_after = res.residual_before_linearised;

  if (spec.confirm) confirm_by_runs(spec, runner, setup, p, added_j, res);
  res.runs_total = runner.total();
  res.runs_now = runner.now();
  res.runs_reused = runner.reused();
  res.runs_failed = runner.failed();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (res.added && !res.confirmed)
    res.decision += fmt::format(" NOT CONFIRMED: the runs with the added effect do not lower the RMSE ({:.3g} -> "
                                "{:.3g}); the linearisation does not hold that far from the start point — restart the "
                                "trace from the calibrated point.", res.error_before.rmse, res.error_after.rmse);
  else if (res.added)
    res.decision += fmt::format(" RMSE {:.3g} -> {:.3g} ({}; pure-error sd {:.3g}); what remains is {}significant "
                                "(p = {:.3g}).", res.error_before.rmse, res.error_after.rmse, res.error_after.basis,
                                res.pure_error_sd, res.residual_after.significant ? "still " : "not ",
                                res.residual_after.p_value);
  return res;
}

}  // namespace granum::trace
