// `granum study joint` as a library workflow: one posterior over every measured condition of a joint file, its
// identifiability report, the per-condition predictions, and the comparison with the sequential procedure.
#include <ostream>

#include <fmt/format.h>

#include "granum/core/atomic_file.hpp"
#include "granum/uncertainty/joint.hpp"
#include "granum/uncertainty/posterior_report.hpp"
#include "granum/uncertainty/posterior_workflow.hpp"
#include "uncertainty/calibration_outcome.hpp"

namespace granum::uncertainty {

using nlohmann::json;

namespace {

// The sequential point (one step after the other, each result frozen) against the joint intervals, and every
// condition's prediction there.
json compare_with_sequential(const JointSpec& spec, const PosteriorResult& post, std::ostream& out) {
  const CalibrationProblem& pb = spec.problem;
  const SequentialResult seq = sequential_estimate(spec);
  out << "\nSequential procedure (one step after the other, each result frozen; no intervals):\n";
  json sj = json::array();
  for (int i = 0; i < pb.dims(); ++i) {
    const auto& ps = post.parameters[static_cast<std::size_t>(i)];
    const bool inside = seq.point(i) >= ps.low && seq.point(i) <= ps.high;
    out << fmt::format("  {:<10} sequential {:8.4f} from {:<34} joint {:8.4f} [{:.4f}, {:.4f}]{}\n", ps.name,
                       seq.point(i), seq.source[static_cast<std::size_t>(i)], ps.median, ps.low, ps.high,
                       inside ? "" : "  OUTSIDE the joint interval");
    sj.push_back({{"name", ps.name}, {"sequential", seq.point(i)}, {"from", seq.source[static_cast<std::size_t>(i)]},
                  {"joint_median", ps.median}, {"joint_low", ps.low}, {"joint_high", ps.high}, {"inside", inside}});
  }
  out << "  conditions at the sequential point:\n";
  json cj = json::array();
  for (const auto& term : pb.terms) {
    double scale = 0, df = 0;
    term.noise(seq.point, scale, df);
    const double f = term.predict(seq.point);
    const double z = (term.data.mean - f) / scale;
    out << fmt::format("    {:<16} measured {:8.3f}  sequential prediction {:8.3f}  ({:+.2f} noise sd)\n", term.name,
                       term.data.mean, f, z);
    cj.push_back({{"condition", term.name}, {"measured_mean", term.data.mean}, {"predicted", f}, {"z", z}});
  }
  return {{"parameters", sj}, {"conditions", cj}};
}

// Drawn over the first condition whose surrogate sees both axes.
void write_joint_svg(const JointRequest& rq, const CalibrationProblem& pb, const PosteriorResult& post, std::ostream& out) {
  for (const auto& term : pb.terms) {
    int hits = 0;
    for (int p : term.parameter) hits += p == post.hdr->fx || p == post.hdr->fy;
    if (hits < 2) continue;
    granum::write_output_file(rq.svg, posterior_svg(pb, post, term, nullptr));
    out << "wrote " << rq.svg << "\n";
    break;
  }
}

}  // namespace

void run_joint(const JointRequest& rq, std::ostream& out) {
  const JointSpec spec = read_joint_spec(rq.spec);
  const CalibrationProblem& pb = spec.problem;
  PosteriorOptions o = posterior_options(rq.chain, 100000, pb);  // more parameters than one condition: longer chains
  if (spec.axes.size() == 2) {
    o.fx = pb.index_of(spec.axes[0]);
    o.fy = pb.index_of(spec.axes[1]);
  }
  const detail::CalibrationOutcome c = detail::calibrate(pb, o, {}, 31);
  const PosteriorResult& post = c.post;

  out << fmt::format("Joint calibration {}: {} parameters, {} measured conditions\n\n", rq.spec, pb.dims(), pb.terms.size());
  detail::print_outcome(pb, c, out);

  json j;
  j["spec"] = rq.spec;
  detail::add_outcome_json(j, pb, c, o.mcmc.seed);
  if (!spec.sequential.empty()) j["sequential"] = compare_with_sequential(spec, post, out);
  if (!rq.json.empty()) {
    granum::write_output_file(rq.json, j.dump(2) + "\n");
    out << "\nwrote " << rq.json << "\n";
  }
  detail::write_samples(rq.samples, pb, c, out);
  if (!rq.svg.empty() && post.hdr) write_joint_svg(rq, pb, post, out);
}

}  // namespace granum::uncertainty
