// `granum study joint SPEC.toml`: one posterior over every measured condition, its identifiability report,
// the per-condition predictions, and the comparison with the sequential procedure.
#include <iostream>

#include <fmt/format.h>

#include "granum/study/joint.hpp"
#include "granum/study/posterior_cli.hpp"
#include "granum/study/posterior_cli_args.hpp"
#include "granum/study/posterior_report.hpp"

namespace granum::study {

using nlohmann::json;

int run_joint_cli(const std::vector<std::string>& args) {
  const CliArgs a = parse_cli_args(args, {"json", "svg", "samples", "seed", "iterations", "thin", "chains"}, {});
  const JointSpec spec = read_joint_spec(a.input);
  const CalibrationProblem& pb = spec.problem;
  PosteriorOptions o = posterior_options(a, pb);
  if (!a.has("iterations")) o.mcmc.iterations = 100000;  // more parameters: longer chains
  if (spec.axes.size() == 2) {
    o.fx = pb.index_of(spec.axes[0]);
    o.fy = pb.index_of(spec.axes[1]);
  }
  const PosteriorResult post = sample_posterior(pb, o);
  IdentifiabilityOptions io_opt;
  io_opt.seed = o.mcmc.seed;
  io_opt.profile_points = 31;
  const IdentifiabilityReport rep = identifiability_report(pb, post, {}, io_opt);
  const auto preds = condition_predictions(pb, post, o.mcmc.seed);

  std::cout << fmt::format("Joint calibration {}: {} parameters, {} measured conditions\n\n", a.input, pb.dims(), pb.terms.size());
  std::cout << format_posterior_report(pb, post) << "\n" << format_identifiability_report(pb, rep) << "\n"
            << format_predictions(preds, post.level);

  json j;
  j["spec"] = a.input;
  j["seed"] = o.mcmc.seed;
  j["posterior"] = posterior_to_json(pb, post);
  j["identifiability"] = identifiability_to_json(pb, rep);
  j["predictions"] = predictions_to_json(preds);
  if (!spec.sequential.empty()) {
    const SequentialResult seq = sequential_estimate(spec);
    std::cout << "\nSequential procedure (one step after the other, each result frozen; no intervals):\n";
    json sj = json::array();
    for (int i = 0; i < pb.dims(); ++i) {
      const auto& ps = post.parameters[static_cast<std::size_t>(i)];
      const bool inside = seq.point(i) >= ps.low && seq.point(i) <= ps.high;
      std::cout << fmt::format("  {:<10} sequential {:8.4f} from {:<34} joint {:8.4f} [{:.4f}, {:.4f}]{}\n", ps.name,
                               seq.point(i), seq.source[static_cast<std::size_t>(i)], ps.median, ps.low, ps.high,
                               inside ? "" : "  OUTSIDE the joint interval");
      sj.push_back({{"name", ps.name}, {"sequential", seq.point(i)}, {"from", seq.source[static_cast<std::size_t>(i)]},
                    {"joint_median", ps.median}, {"joint_low", ps.low}, {"joint_high", ps.high}, {"inside", inside}});
    }
    std::cout << "  conditions at the sequential point:\n";
    json cj = json::array();
    for (std::size_t t = 0; t < pb.terms.size(); ++t) {
      const auto& term = pb.terms[t];
      double scale = 0, df = 0;
      term.noise(seq.point, scale, df);
      const double f = term.predict(seq.point);
      const double z = (term.data.mean - f) / scale;
      std::cout << fmt::format("    {:<16} measured {:8.3f}  sequential prediction {:8.3f}  ({:+.2f} noise sd)\n", term.name,
                               term.data.mean, f, z);
      cj.push_back({{"condition", term.name}, {"measured_mean", term.data.mean}, {"predicted", f}, {"z", z}});
    }
    j["sequential"] = {{"parameters", sj}, {"conditions", cj}};
  }
  if (a.has("json")) {
    write_cli_file(a.value("json"), j.dump(2) + "\n");
    std::cout << "\nwrote " << a.value("json") << "\n";
  }
  if (a.has("samples")) {
    write_cli_file(a.value("samples"), samples_csv(pb, post));
    std::cout << "wrote " << a.value("samples") << "\n";
  }
  if (a.has("svg") && post.hdr) {
    // Drawn over the first condition whose surrogate sees both axes.
    for (const auto& term : pb.terms) {
      int hits = 0;
      for (int p : term.parameter) hits += p == post.hdr->fx || p == post.hdr->fy;
      if (hits < 2) continue;
      write_cli_file(a.value("svg"), posterior_svg(pb, post, term, nullptr));
      std::cout << "wrote " << a.value("svg") << "\n";
      break;
    }
  }
  return 0;
}

}  // namespace granum::study
