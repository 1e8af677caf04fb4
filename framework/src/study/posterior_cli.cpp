// `granum study posterior FIT.json --data CSV --response COL ...`: the calibration posterior of one measured
// condition against a fitted response surface, with its identifiability report and solution band.
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/core/atomic_file.hpp"
#include "granum/io/csv_table.hpp"
#include "granum/io/json_file.hpp"
#include "granum/study/posterior_cli.hpp"
#include "granum/study/posterior_cli_args.hpp"
#include "granum/study/posterior_data.hpp"
#include "granum/study/posterior_report.hpp"

namespace granum::study {

namespace fs = std::filesystem;
using nlohmann::json;

const char* posterior_usage() {
  return R"(  granum study posterior FIT.json --data MEASURED.csv --response COL [--where COL=VALUE[,...]]
                   [--range A=0:0.6,B=0:0.6] [--prior A=normal:MEAN:SD[,...]] [--fixed F=VALUE[,...]]
                   [--axes A,B] [--chains 4] [--iterations 50000] [--thin 1] [--seed 1]
                   [--candidate NAME=FIT.json:SD[:N]]... [--json OUT.json] [--svg OUT.svg] [--samples OUT.csv]
      Student-t likelihood of the measured replicate mean plus the surface's prediction variance; prior = the box
      (uniform) or declared normals; adaptive Metropolis with split R-hat / ESS; identifiability report; a
      --candidate is an extra response (its fit, measurement sd, replicates) ranked by the expected shrink.
  granum study joint SPEC.toml [--json OUT.json] [--svg OUT.svg] [--samples OUT.csv] [--seed N] [--iterations N] [--thin N]
      one likelihood over several measured conditions (see docs/uncertainty.md for the file format).
)";
}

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

}  // namespace

int run_posterior_cli(const std::vector<std::string>& args) {
  const CliArgs a = parse_cli_args(args, {"data", "response", "where", "range", "prior", "fixed", "axes", "chains",
                                          "iterations", "thin", "seed", "json", "svg", "samples"}, {"candidate"});
  const auto surrogate = load_surrogate(a.input);
  const json fit = io::read_json(a.input);
  const ResponseModel& m = surrogate->model;

  // Parameters: every factor of the fit not held fixed; box from --range, else the design's range.
  const auto fixed = parse_assignments(a.value("fixed"), "--fixed");
  std::vector<std::pair<std::string, double>> fixed_num;
  for (const auto& [k, v] : fixed) {
    if (std::find(m.factors.begin(), m.factors.end(), k) == m.factors.end())
      throw std::invalid_argument(fmt::format("--fixed: '{}' is not a factor of {}", k, a.input));
    fixed_num.emplace_back(k, cli_number(v, "--fixed"));
  }
  CalibrationProblem pb;
  for (int f = 0; f < m.k(); ++f) {
    const std::string& name = m.factors[static_cast<std::size_t>(f)];
    bool is_fixed = false;
    for (const auto& fx : fixed_num) is_fixed = is_fixed || fx.first == name;
    if (is_fixed) continue;
    Parameter p;
    p.name = name;
    p.lower = fit.contains("factor_min") ? fit["factor_min"].value(name, m.coding[f].decode(-1)) : m.coding[f].decode(-1);
    p.upper = fit.contains("factor_max") ? fit["factor_max"].value(name, m.coding[f].decode(1)) : m.coding[f].decode(1);
    pb.parameters.push_back(p);
  }
  if (pb.parameters.empty()) throw std::invalid_argument("every factor is --fixed: nothing to calibrate");
  apply_ranges_and_priors(pb, a.value("range"), a.value("prior"));

  const Observation obs = observation_from_csv(a.need("data"), a.need("response"), parse_assignments(a.value("where"), "--where"));
  const std::string where = a.value("where");
  pb.terms.push_back(pb.make_term(where.empty() ? a.need("response") : fmt::format("{} ({})", a.need("response"), where),
                                  surrogate, obs, {}, fixed_num));

  PosteriorOptions o = posterior_options(a, pb);
  const PosteriorResult post = sample_posterior(pb, o);

  std::vector<CandidateExperiment> cands;
  for (const auto& spec : a.list("candidate")) {
    // NAME=FIT.json:SD[:N]
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument(fmt::format("--candidate: '{}' is not NAME=FIT.json:SD[:N]", spec));
    std::vector<std::string> parts;
    std::string rest = spec.substr(eq + 1), cur;
    for (char c : rest) { if (c == ':') { parts.push_back(cur); cur.clear(); } else cur += c; }
    parts.push_back(cur);
    if (parts.size() < 2 || parts.size() > 3) throw std::invalid_argument(fmt::format("--candidate: '{}' is not NAME=FIT.json:SD[:N]", spec));
    CandidateExperiment c;
    c.name = spec.substr(0, eq);
    c.surrogate = load_surrogate(parts[0]);
    c.noise_sd = cli_number(parts[1], "--candidate SD");
    c.replicates = parts.size() == 3 ? static_cast<int>(cli_number(parts[2], "--candidate N")) : 1;
    if (!(c.noise_sd > 0) || c.replicates < 1) throw std::invalid_argument("--candidate: SD must be > 0 and N >= 1");
    const LikelihoodTerm t = pb.make_term(c.name, c.surrogate, Observation{2, 0, 1, true}, {}, fixed_num);
    c.parameter = t.parameter;
    c.fixed = t.fixed;
    cands.push_back(c);
  }
  IdentifiabilityOptions io_opt;
  io_opt.seed = o.mcmc.seed;
  const IdentifiabilityReport rep = identifiability_report(pb, post, cands, io_opt);
  const auto preds = condition_predictions(pb, post, o.mcmc.seed);

  std::cout << fmt::format("Calibration posterior of {} against {} (measured: {}, n = {}, mean {:.4f}, sd {:.4f})\n\n",
                           m.response, a.input, a.need("data"), obs.n, obs.mean, obs.sd);
  std::cout << format_posterior_report(pb, post) << "\n" << format_identifiability_report(pb, rep) << "\n"
            << format_predictions(preds, post.level);
  std::optional<SolutionBand> band;
  if (pb.dims() >= 2 && post.hdr) {
    band = solution_band(pb, pb.terms[0], post.map, post.hdr->fx, post.hdr->fy, post.level);
    if (!band->empty())
      std::cout << fmt::format("\nSolution set (iso-line of the measured mean): length {:.4f}; {} spans [{:.4f}, {:.4f}], {} spans [{:.4f}, {:.4f}];"
                               " {:g} % band thickness across the line {:.4f} (min) {:.4f} (median) {:.4f} (max)\n",
                               band->length, pb.parameters[static_cast<std::size_t>(band->fx)].name, band->range_min(0), band->range_max(0),
                               pb.parameters[static_cast<std::size_t>(band->fy)].name, band->range_min(1), band->range_max(1),
                               100 * post.level, band->thickness_min, band->thickness_median, band->thickness_max);
    else
      std::cout << "\nSolution set: the measured mean is not reached inside the box (no iso-line)\n";
  }
  if (a.has("json")) {
    json j;
    j["fit"] = a.input;
    j["data"] = {{"file", a.need("data")}, {"response", a.need("response")}, {"where", where}, {"n", obs.n},
                 {"mean", obs.mean}, {"sd", obs.sd}};
    j["posterior"] = posterior_to_json(pb, post);
    j["identifiability"] = identifiability_to_json(pb, rep);
    j["predictions"] = predictions_to_json(preds);
    if (band) j["solution_set"] = band_to_json(pb, *band);
    j["seed"] = o.mcmc.seed;
    write_cli_file(a.value("json"), j.dump(2) + "\n");
    std::cout << "\nwrote " << a.value("json") << "\n";
  }
  if (a.has("samples")) {
    write_cli_file(a.value("samples"), samples_csv(pb, post));
    std::cout << "wrote " << a.value("samples") << "\n";
  }
  if (a.has("svg")) {
    if (!post.hdr) throw std::invalid_argument("--svg needs two calibrated parameters");
    write_cli_file(a.value("svg"), posterior_svg(pb, post, pb.terms[0], band ? &*band : nullptr));
    std::cout << "wrote " << a.value("svg") << "\n";
  }
  return 0;
}

}  // namespace granum::study
