// scratch baseline measurement (temporary)
#include <catch2/catch.hpp>
#include <iostream>
#include "granum/trace/trace.hpp"
#include "robust_synthetic.hpp"
using namespace granum::trace;
namespace {
const std::vector<std::string> kMany = {"A3", "B3", "A2B", "AB2", "A4", "B4", "A3B", "AB3", "A2B2",
                                        "tan_deg", "log", "sqrt", "boxcox"};
TraceResult tr(const TraceData& d, const std::vector<std::string>& cands) {
  return run_trace(d, make_surrogate(d, "quadratic"), parse_candidates(cands, d.factors));
}
}
TEST_CASE("scratch bad run", "[.scratch]") {
  const Eigen::MatrixXd c = synth::ccd_coded();
  int flagged = 0, sig = 0, added = 0, rerun = 0, addnear = 0, nullflag = 0, nullsig = 0;
  for (std::uint64_t seed = 6000; seed < 6100; ++seed) {
    const int p = static_cast<int>(seed % 4);
    const double ca = c(p, 0), cb = c(p, 1);
    robust::Spec s;
    s.replicates = 4;
    s.mean = [=](double a, double b) { return synth::quadratic(a, b) + (a == ca && b == cb ? 4.0 : 0.0); };
    const auto d = robust::generate(seed, s);
    const auto r = tr(d, kMany);
    sig += r.significant;
    bool f = false;
    for (const auto& o : r.outliers) {
      const double a = (d.x(o.observation, 0) - 0.3) / 0.15, b = (d.x(o.observation, 1) - 0.3) / 0.15;
      f = f || (std::abs(a - ca) < 1e-9 && std::abs(b - cb) < 1e-9);
    }
    flagged += f;
    added += r.added.has_value();
    if (r.added) std::cout << "seed " << seed << " added " << *r.added << "\n";
    addnear += r.unexplained.advice.find("add runs near") != std::string::npos;
    rerun += r.unexplained.advice.find("re-run") != std::string::npos;
  }
  for (std::uint64_t seed = 7000; seed < 7100; ++seed) {
    robust::Spec s;
    s.replicates = 4;
    const auto r = tr(robust::generate(seed, s), kMany);
    nullflag += !r.outliers.empty();
    nullsig += r.significant;
  }
  std::cout << "bad run: significant " << sig << " flagged " << flagged << " added " << added << " advice add-near "
            << addnear << " rerun " << rerun << "; null: outlier " << nullflag << " significant " << nullsig << "\n";
}
TEST_CASE("scratch confounded covariate", "[.scratch]") {
  for (double sdw : {0.1, 0.15, 0.2}) for (double eff : {1.0, 2.0, 4.0}) {
    robust::Spec s;
    s.replicates = 4;
    s.covariate = [=](double a, double, std::mt19937_64& rng) { return a + sdw * synth::gauss(rng); };
    s.covariate_effect = eff;
    int conf = 0, sig = 0; double vif = 0; int nv = 0;
    auto cands = kMany; cands.push_back("covariate:W");
    for (std::uint64_t seed = 8000; seed < 8200; ++seed) {
      const auto r = tr(robust::generate(seed, s), cands);
      sig += r.significant;
      for (const auto& k : r.confounded) if (k.candidate == "covariate:W") { ++conf; vif += k.vif; ++nv; }
    }
    std::cout << "sdw " << sdw << " eff " << eff << ": significant " << sig << " confounded W " << conf << "/200 mean vif " << (nv ? vif / nv : 0) << "\n";
  }
}
TEST_CASE("scratch item2 exact", "[.scratch2]") {
  auto cands = kMany; cands.push_back("covariate:W");
  for (int ctl = 0; ctl < 3; ++ctl) {
    robust::Spec s;
    s.replicates = 4;
    if (ctl == 0) s.covariate = [](double a, double, std::mt19937_64& rng) { return a + 0.2 * synth::gauss(rng); };
    if (ctl == 1) s.covariate = [](double, double, std::mt19937_64& rng) { return synth::gauss(rng); };
    if (ctl == 2) s.covariate = [](double, double b, std::mt19937_64& rng) { return b * b * b / 8 + 0.05 * synth::gauss(rng); };
    s.covariate_effect = 3.0;
    int conf = 0, sig = 0, confdecl = 0;
    const std::uint64_t base = ctl == 0 ? 8000 : ctl == 1 ? 8500 : 8800;
    for (std::uint64_t seed = base; seed < base + 200; ++seed) {
      const auto d = robust::generate(seed, s);
      const auto r = tr(d, cands);
      sig += r.significant;
      for (const auto& k : r.confounded) if (k.candidate == "covariate:W") { ++conf; break; }
      const auto r2 = tr(d, kMany);
      for (const auto& k : r2.confounded) if (k.candidate == "covariate:W") { ++confdecl; break; }
    }
    std::cout << "ctl " << ctl << ": significant " << sig << " confounded W (candidate) " << conf << "/200, declared only " << confdecl << "\n";
  }
}
