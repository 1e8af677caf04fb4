// The SIMD-lane form of the contact laws (granum/kernels/lanes.hpp) against their scalar eval(), which the other
// engine tests verify against analytic solutions: the same batches through BatchedContactModel with the lane loop
// and with the scalar loop must give the same forces, torques, normal forces, energies and history. Bit for bit
// without FMA (every operation is exactly rounded in both forms, in the same order); with FMA contraction
// (-march=native) the compiler may fuse the two forms differently, so then to rounding.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "engine_test_helpers.hpp"

namespace granum::test {
namespace {

using kernels::BatchedContactModel;
using kernels::LoopForm;

// Three materials; pair (0,1) frictionless, pair (1,1) without rolling friction, so every branch of the laws runs.
struct Tables {
  MaterialTable m;
  InteractionTable t{3};
  Tables() {
    m.add(material("seed", 1.13e7, 0.22, 1370));
    m.add(material("steel", 7.0e10, 0.3, 7800));
    m.add(material("pla", 1.2e9, 0.35, 1240));
    set_pair(t, 0, 0, 0.4, 0.3, 0.3);
    set_pair(t, 0, 1, 0.5, 0.0, 0.2);
    set_pair(t, 0, 2, 0.6, 0.5, 0.1);
    set_pair(t, 1, 1, 0.7, 0.4, 0.0);
    set_pair(t, 1, 2, 0.3, 0.2, 0.4);
    set_pair(t, 2, 2, 0.5, 0.6, 0.5);
  }
};

Vec3 unit(std::mt19937_64& g) {
  std::normal_distribution<Real> z;
  Vec3 v(z(g), z(g), z(g));
  return v.normalized();
}

// Random contacts in the drum's ranges; the stored tangential displacement spans sticking and sliding.
std::vector<ContactIn> contacts(std::size_t n, std::mt19937_64& g) {
  std::uniform_real_distribution<Real> u(0, 1);
  std::vector<ContactIn> in(n);
  for (ContactIn& c : in) {
    c.n = unit(g);
    c.overlap = 1e-6 * std::pow(10.0, 2.0 * u(g));
    c.v_rel = 0.2 * u(g) * unit(g);
    c.wall = u(g) < 0.25;
    c.r_i = 1e-3 * (1.0 + 2.0 * u(g));
    c.r_j = c.wall ? 0 : 1e-3 * (1.0 + 2.0 * u(g));
    c.r_eff = c.wall ? c.r_i : c.r_i * c.r_j / (c.r_i + c.r_j);
    c.m_eff = 1e-5 * (1.0 + u(g));
    c.arm_i = c.r_i * (1.0 + 2.0 * u(g));
    c.arm_j = c.wall ? 0 : c.r_j * (1.0 + 2.0 * u(g));
    c.omega_i = u(g) < 0.15 ? Vec3::Zero() : Vec3(20.0 * u(g) * unit(g));
    c.omega_j = c.wall || u(g) < 0.15 ? Vec3::Zero() : Vec3(20.0 * u(g) * unit(g));
    const Index a = static_cast<Index>(3 * u(g)), b = static_cast<Index>(3 * u(g));
    c.pair = a * 3 + b;
  }
  return in;
}

struct Result {
  std::vector<ContactOut> out;
  std::vector<Real> history;
};

// overwrite: the outputs start as NaN and the batch says so (ContactBatch::overwrite); else they start cleared.
template <class Model>
Result run(const Model& model, const std::vector<ContactIn>& contacts, std::vector<Real> history, int stride,
           bool overwrite = false) {
  const std::vector<ContactInBlock> in = to_blocks(contacts);
  std::vector<ContactOutBlock> out(in.size());
  if (overwrite) {
    const ContactOut nan{Vec3::Constant(NAN), Vec3::Constant(NAN), Vec3::Constant(NAN), NAN, NAN, NAN};
    for (auto& b : out)
      for (int l = 0; l < static_cast<int>(kContactBlock); ++l) b.set(l, nan);
  }
  Result r;
  r.history = std::move(history);
  ContactBatch batch;
  batch.in = in;
  batch.out = out;
  batch.count = contacts.size();
  batch.history = stride > 0 ? r.history.data() : nullptr;
  batch.history_stride = stride;
  batch.overwrite = overwrite;
  StepContext ctx;
  ctx.dt = 5e-6;
  model.compute(batch, ctx);
  for (std::size_t k = 0; k < contacts.size(); ++k) r.out.push_back(batch.output(k));
  return r;
}

bool same(Real a, Real b) {
#if defined(__FMA__)
  return std::abs(a - b) <= 1e-12 * std::max({std::abs(a), std::abs(b), 1e-300});
#else
  return std::memcmp(&a, &b, sizeof(Real)) == 0;  // bit for bit, signed zeros included
#endif
}
bool same(const Vec3& a, const Vec3& b) { return same(a.x(), b.x()) && same(a.y(), b.y()) && same(a.z(), b.z()); }

void check_same(const ContactOut& a, const ContactOut& b) {
  CHECK(same(a.force, b.force));
  CHECK(same(a.torque_i, b.torque_i));
  CHECK(same(a.torque_j, b.torque_j));
  CHECK(same(a.fn, b.fn));
  CHECK(same(a.fn_elastic, b.fn_elastic));
  CHECK(same(a.energy, b.energy));
}

// Runs Law through both loops on batches of every size from 1 to 2 kLanes + 1 and on one of 1000 contacts;
// returns how many contacts slid (|F_t| at the Coulomb limit) so a caller can check both regimes were exercised.
template <class Law>
std::size_t check_lanes_match_scalar(const Law& law) {
  Tables tab;
  BatchedContactModel<Law> lanes(law);
  BatchedContactModel<Law, LoopForm::scalar> scalar(law);
  REQUIRE(lanes.uses_lanes());
  REQUIRE_FALSE(scalar.uses_lanes());
  lanes.prepare(tab.m, tab.t);
  scalar.prepare(tab.m, tab.t);
  std::mt19937_64 g(2026);
  std::vector<std::size_t> sizes;
  for (std::size_t s = 1; s <= 2 * kernels::kLanes + 1; ++s) sizes.push_back(s);
  sizes.push_back(1000);
  std::size_t sliding = 0;
  for (std::size_t n : sizes) {
    const std::vector<ContactIn> in = contacts(n, g);
    const int stride = Law::kHistory;
    std::vector<Real> hist(n * static_cast<std::size_t>(stride));
    std::normal_distribution<Real> z;
    for (Real& x : hist) x = 2e-5 * z(g);  // |delta_t| ~ overlap: some stick, some reach the friction limit
    const Result a = run(lanes, in, hist, stride), b = run(scalar, in, hist, stride);
    for (std::size_t k = 0; k < n; ++k) {
      INFO("batch of " << n << ", contact " << k << ", wall " << in[k].wall << ", pair " << in[k].pair);
      check_same(a.out[k], b.out[k]);
      const Vec3 ft = b.out[k].force - b.out[k].force.dot(in[k].n) * in[k].n;
      const Real mu = tab.t.get(in[k].pair / 3, in[k].pair % 3, "static_friction");
      if (mu > 0 && std::abs(ft.norm() - mu * std::abs(b.out[k].fn)) <= 1e-9 * mu * std::abs(b.out[k].fn)) ++sliding;
    }
    for (std::size_t q = 0; q < hist.size(); ++q) CHECK(same(a.history[q], b.history[q]));
  }
  return sliding;
}

}  // namespace

TEST_CASE("lane form of Hertz-Mindlin + CDT rolling (EDEM semantics, COM lever) matches the scalar law", "[lanes]") {
  const std::size_t sliding = check_lanes_match_scalar(HMCdt{});
  // both regimes of the friction law ran (about 1000 + 45 contacts in all)
  CHECK(sliding > 100);
  CHECK(sliding < 900);
}

TEST_CASE("lane form matches the scalar law for every option of the lane-capable laws", "[lanes]") {
  HMCdt radius;
  radius.rolling.lever_radius = true;
  check_lanes_match_scalar(radius);
  HMCdt liggghts;
  liggghts.rolling.liggghts = true;
  check_lanes_match_scalar(liggghts);
  HMNone plain;
  plain.normal.limit_force = true;  // F_n >= 0: the clamp runs on receding contacts
  plain.tangential.damping = false;
  check_lanes_match_scalar(plain);
}

TEST_CASE("a full law told to overwrite its outputs sets every one: the same as adding to cleared outputs",
          "[lanes]") {
  // Reference: adding to zero is exact, so overwriting (ContactBatch::overwrite, which lets the engine skip clearing
  // the outputs) must give the same bits, in the lane loop and in the scalar loop; a field left unset would keep
  // the NaN the outputs start with here.
  Tables tab;
  BatchedContactModel<HMCdt> lanes;
  BatchedContactModel<HMCdt, LoopForm::scalar> scalar;
  BatchedContactModel<HMEpsd> epsd;  // no lane form
  CHECK(lanes.info().overwrites_outputs);
  lanes.prepare(tab.m, tab.t);
  scalar.prepare(tab.m, tab.t);
  epsd.prepare(tab.m, tab.t);
  std::mt19937_64 g(7);
  const auto check = [&](const auto& model, std::size_t n) {
    const std::vector<ContactIn> in = contacts(n, g);
    const int stride = model.info().history_doubles;
    std::vector<Real> hist(n * static_cast<std::size_t>(stride), 1e-6);
    const Result a = run(model, in, hist, stride, true), b = run(model, in, hist, stride, false);
    for (std::size_t k = 0; k < n; ++k) {
      INFO("batch of " << n << ", contact " << k);
      check_same(a.out[k], b.out[k]);
    }
  };
  for (std::size_t n : {1, 3, 4, 5, 9, 200}) {
    check(lanes, n);
    check(scalar, n);
    check(epsd, n);
  }
}

TEST_CASE("a law without a lane form runs contact by contact", "[lanes]") {
  STATIC_REQUIRE_FALSE(BatchedContactModel<HMEpsd>::uses_lanes());
  STATIC_REQUIRE(BatchedContactModel<HMCdt>::uses_lanes());
}

}  // namespace granum::test
