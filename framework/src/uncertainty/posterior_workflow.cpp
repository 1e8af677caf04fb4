// `granum study posterior` as a library workflow: the calibration posterior of one measured condition against a
// fitted response surface, its identifiability report, candidate experiments and solution band.
#include <algorithm>
#include <memory>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/core/atomic_file.hpp"
#include "granum/io/json_file.hpp"
#include "granum/uncertainty/posterior_data.hpp"
#include "granum/uncertainty/posterior_report.hpp"
#include "granum/uncertainty/posterior_workflow.hpp"
#include "uncertainty/calibration_outcome.hpp"

namespace granum::uncertainty {

using nlohmann::json;

namespace {

std::shared_ptr<const Surrogate> load_surrogate(const std::string& path) {
  const json j = io::read_json(path);
  try {
    auto s = std::make_shared<Surrogate>(surrogate_from_json(j));
    if (s->name.empty()) s->name = path;
    return s;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}:1:1: error: {}", path, e.what()));
  }
}

std::string where_text(const PosteriorRequest& rq) {
  std::string s;
  for (const auto& [k, v] : rq.where) s += (s.empty() ? "" : ",") + k + "=" + v;
  return s;
}

// Every factor of the fit not held fixed; its box the design's range.
CalibrationProblem problem_of(const PosteriorRequest& rq, const study::ResponseModel& m, const json& fit) {
  for (const auto& [k, v] : rq.fixed)
    if (std::find(m.factors.begin(), m.factors.end(), k) == m.factors.end())
      throw std::invalid_argument(fmt::format("--fixed: '{}' is not a factor of {}", k, rq.fit));
  CalibrationProblem pb;
  for (int f = 0; f < m.k(); ++f) {
    const std::string& name = m.factors[static_cast<std::size_t>(f)];
    bool is_fixed = false;
    for (const auto& fx : rq.fixed) is_fixed = is_fixed || fx.first == name;
    if (is_fixed) continue;
    Parameter p;
    p.name = name;
    p.lower = fit.contains("factor_min") ? fit["factor_min"].value(name, m.coding[f].decode(-1)) : m.coding[f].decode(-1);
    p.upper = fit.contains("factor_max") ? fit["factor_max"].value(name, m.coding[f].decode(1)) : m.coding[f].decode(1);
    pb.parameters.push_back(p);
  }
  if (pb.parameters.empty()) throw std::invalid_argument("every factor is --fixed: nothing to calibrate");
  apply_ranges_and_priors(pb, rq.ranges, rq.priors);
  return pb;
}

std::vector<CandidateExperiment> candidates_of(const PosteriorRequest& rq, const CalibrationProblem& pb) {
  std::vector<CandidateExperiment> cands;
  for (const auto& cr : rq.candidates) {
    if (!(cr.noise_sd > 0) || cr.replicates < 1) throw std::invalid_argument("--candidate: SD must be > 0 and N >= 1");
    CandidateExperiment c;
    c.name = cr.name;
    c.surrogate = load_surrogate(cr.fit);
    c.noise_sd = cr.noise_sd;
    c.replicates = cr.replicates;
    const LikelihoodTerm t = pb.make_term(c.name, c.surrogate, Observation{2, 0, 1, true}, {}, rq.fixed);
    c.parameter = t.parameter;
    c.fixed = t.fixed;
    cands.push_back(c);
  }
  return cands;
}

void report_solution_band(const CalibrationProblem& pb, const PosteriorResult& post, const SolutionBand& band,
                          std::ostream& out) {
  if (band.empty()) {
    out << "\nSolution set: the measured mean is not reached inside the box (no iso-line)\n";
    return;
  }
  out << fmt::format("\nSolution set (iso-line of the measured mean): length {:.4f}; {} spans [{:.4f}, {:.4f}], {} spans [{:.4f}, {:.4f}];"
                     " {:g} % band thickness across the line {:.4f} (min) {:.4f} (median) {:.4f} (max)\n",
                     band.length, pb.parameters[static_cast<std::size_t>(band.fx)].name, band.range_min(0), band.range_max(0),
                     pb.parameters[static_cast<std::size_t>(band.fy)].name, band.range_min(1), band.range_max(1),
                     100 * post.level, band.thickness_min, band.thickness_median, band.thickness_max);
}

}  // namespace

void run_posterior(const PosteriorRequest& rq, std::ostream& out) {
  const auto surrogate = load_surrogate(rq.fit);
  const json fit = io::read_json(rq.fit);
  const study::ResponseModel& m = surrogate->model;
  CalibrationProblem pb = problem_of(rq, m, fit);
  const Observation obs = observation_from_csv(rq.data, rq.response, rq.where);
  const std::string where = where_text(rq);
  pb.terms.push_back(pb.make_term(where.empty() ? rq.response : fmt::format("{} ({})", rq.response, where), surrogate,
                                  obs, {}, rq.fixed));

  const PosteriorOptions o = posterior_options(rq.chain, 50000, pb, rq.axes);
  const detail::CalibrationOutcome c = detail::calibrate(pb, o, candidates_of(rq, pb), 0);
  const PosteriorResult& post = c.post;

  out << fmt::format("Calibration posterior of {} against {} (measured: {}, n = {}, mean {:.4f}, sd {:.4f})\n\n",
                     m.response, rq.fit, rq.data, obs.n, obs.mean, obs.sd);
  detail::print_outcome(pb, c, out);
  std::optional<SolutionBand> band;
  if (pb.dims() >= 2 && post.hdr) {
    band = solution_band(pb, pb.terms[0], post.map, post.hdr->fx, post.hdr->fy, post.level);
    report_solution_band(pb, post, *band, out);
  }
  if (!rq.json.empty()) {
    json j;
    j["fit"] = rq.fit;
    j["data"] = {{"file", rq.data}, {"response", rq.response}, {"where", where}, {"n", obs.n},
                 {"mean", obs.mean}, {"sd", obs.sd}};
    detail::add_outcome_json(j, pb, c, o.mcmc.seed);
    if (band) j["solution_set"] = band_to_json(pb, *band);
    granum::write_output_file(rq.json, j.dump(2) + "\n");
    out << "\nwrote " << rq.json << "\n";
  }
  detail::write_samples(rq.samples, pb, c, out);
  if (!rq.svg.empty()) {
    if (!post.hdr) throw std::invalid_argument("--svg needs two calibrated parameters");
    granum::write_output_file(rq.svg, posterior_svg(pb, post, pb.terms[0], band ? &*band : nullptr));
    out << "wrote " << rq.svg << "\n";
  }
}

}  // namespace granum::uncertainty
