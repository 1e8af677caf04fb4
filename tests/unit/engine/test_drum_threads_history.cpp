// Verification (6) drum co-rotation, (7) bitwise identical results with 1 and 2 threads, (8) contact history
// across neighbour rebuilds and its reset when a contact opens; plus wall geometry and the composite model.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "engine_test_helpers.hpp"
#include "granum/engine/composite_contact_model.hpp"
#include "granum/walls/stl_wall.hpp"

using namespace granum;
using namespace granum::test;

namespace {

struct DrumCase {
  Real mu = 0.8, mu_r = 0.1;
  Real rpm = 10;
  Real start = 0.4;  // drum at rest while the bed settles
  int threads = 1;
  Real skin = 0;
  int chunk = 2048;
  int reorder_every = 0;
  Real D = 0.04, L = 0.012;
  bool euler = false;             // first-order integrator (default: velocity Verlet)
  long long check_every = 1000;   // health check interval, steps
  std::function<std::unique_ptr<Inserter>()> make_inserter;  // none when empty
};

std::unique_ptr<Simulation> drum_sim(const DrumCase& c) {
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Index mp = s.materials.add(material("p", 1e6, 0.3, 1000));
  const Index mw = s.materials.add(material("steel", 7e10, 0.3, 7800));
  s.interactions = InteractionTable(2);
  for (Index a = 0; a < 2; ++a)
    for (Index b = 0; b < 2; ++b) set_pair(s.interactions, a, b, 0.4, c.mu, c.mu_r);
  const Real r = 2e-3;
  s.shapes = {sphere_class(r, mp)};
  s.contact = model(HMCdt{});
  s.dt_rayleigh_fraction = 0.3;
  s.threads = c.threads;
  s.skin = c.skin;
  s.contact_chunk = c.chunk;
  s.reorder_every = c.reorder_every;
  s.reorder_min_spheres = 0;  // renumber this small system too
  if (c.euler) s.integrator = own<Integrator>(std::make_unique<EulerIntegrator>());
  s.checks.every = c.check_every;
  if (c.make_inserter) s.inserters.push_back(own<Inserter>(c.make_inserter()));
  DrumConfig d;
  d.inner_diameter = c.D;
  d.inner_length = c.L;
  d.plate_angle_deg = 90;  // axis +y
  d.rpm = c.rpm;
  d.start_time = c.start;
  d.shell_material = d.base_material = d.cover_material = mw;
  s.walls.push_back(own<Wall>(std::make_unique<DrumWall>(d)));
  auto sim = std::make_unique<Simulation>(std::move(s));
  // a loose lattice in the lower half of the drum
  const Real R = 0.5 * c.D, h = 2.2 * r;
  int k = 0;
  for (Real y = r * 1.1; y < c.L - r * 1.1; y += h)
    for (Real x = -R; x < R; x += h)
      for (Real z = -R; z < 0.3 * R; z += h) {
        const Vec3 p(x + 0.1 * r * ((k * 7) % 3), y, z);
        ++k;
        if (std::hypot(p.x(), p.z()) < R - 1.1 * r && sim->is_free(0, p, Quat::Identity()))
          sim->add_body(0, p, Quat::Identity(), Vec3::Zero());
      }
  return sim;
}

// Mean angular velocity of the bodies about the drum axis (+y through the origin), over the drum's.
Real corotation(const Simulation& sim, Real rpm) {
  const auto& b = sim.state().bodies;
  Real sum = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const Vec3 rho(b.x[k].x(), 0, b.x[k].z());
    sum += rho.cross(b.v[k]).y() / rho.squaredNorm();
  }
  return sum / static_cast<Real>(b.size()) / (rpm * 2 * kPi / 60);
}

// A wider drum (a few hundred spheres) cut into contact chunks of 64 slots, so that two threads both take part;
// the drum turns from `start`.
DrumCase small_chunks(Real start) {
  DrumCase c;
  c.D = 0.06;
  c.L = 0.016;
  c.start = start;
  c.chunk = 64;
  return c;
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST_CASE("drum: a frictional bed co-rotates with a slow drum, a frictionless one does not",
          "[engine][verification]") {
  // Reference: solid-body rotation. With mu = 0.8 the bed is carried with the shell (mean angular velocity of the
  // particles about the axis = drum's, before the bed reaches its angle of repose: 15 deg after 0.25 s at 10 rpm);
  // with mu = 0 everywhere the shell slides under the bed (ratio ~ 0). Criteria: > 0.8 resp. |ratio| < 0.1.
  DrumCase c;
  auto sim = drum_sim(c);
  REQUIRE(sim->state().bodies.size() >= 30);
  while (sim->time() < c.start + 0.25) sim->step();
  const Real ratio = corotation(*sim, c.rpm);
  INFO("bodies " << sim->state().bodies.size() << ", co-rotation ratio (mu = 0.8) " << ratio);
  CHECK(ratio > 0.8);
  CHECK(ratio < 1.2);
  DrumCase f = c;
  f.mu = 0;
  f.mu_r = 0;
  auto sim0 = drum_sim(f);
  while (sim0->time() < f.start + 0.25) sim0->step();
  const Real ratio0 = corotation(*sim0, f.rpm);
  INFO("co-rotation ratio (mu = 0) " << ratio0);
  CHECK(std::abs(ratio0) < 0.1);
}

TEST_CASE("drum: results are bitwise identical with 1 and 2 threads", "[engine][verification]") {
  // Reference: the fixed-order reduction (each body gets its contacts in slot order) makes every floating-point sum
  // independent of the thread count; so does the renumbering of the bodies in space order (a function of the
  // positions only). Small chunks so that both threads really take part.
  DrumCase c = small_chunks(0.05);
  c.reorder_every = GENERATE(0, 3);
  INFO("reorder_every " << c.reorder_every);
  auto a = drum_sim(c);
  c.threads = 2;
  auto b = drum_sim(c);
  REQUIRE(a->state().bodies.size() > 100);
  for (int k = 0; k < 1500; ++k) {
    a->step();
    b->step();
  }
  CHECK(a->n_contacts() > 50);
  CHECK(bitwise_equal(a->state().bodies.x, b->state().bodies.x));
  CHECK(bitwise_equal(a->state().bodies.v, b->state().bodies.v));
  CHECK(bitwise_equal(a->state().bodies.L, b->state().bodies.L));
}

namespace {

// Drops one sphere near the top of the drum at every step of [t0, t1) (rain): while it is active, steps() must
// give control back before each step.
class TestRain : public Inserter {
 public:
  explicit TestRain(Real x) : x_(x) {}
  void set_window(Real t0, Real t1) {
    t0_ = t0;
    t1_ = t1;
  }
  void insert(InsertionTarget& target, std::mt19937_64&, Real time) override {
    if (!active(time)) return;
    const Vec3 p(x_ + 1e-3 * static_cast<Real>(n_ % 5), 6e-3, 1e-2);
    if (target.is_free(0, p, Quat::Identity())) target.add_body(0, p, Quat::Identity(), Vec3::Zero());
    ++n_;
  }
  bool active(Real time) const override { return time >= t0_ && time < t1_; }

 private:
  Real t0_ = 0, t1_ = 0, x_;
  int n_ = 0;
};

}  // namespace

TEST_CASE("many steps in one parallel region equal as many single steps, bit for bit", "[engine][verification]") {
  // Reference: steps(n) runs the steps between two serial events (an active inserter, a health check) in one
  // parallel region, with the clock, the wall poses and the rebuild check's state kept by the master thread; the
  // arithmetic is the same as one step per call, so the trajectories must agree bit for bit. Both integrator
  // orders (the first-order one measures the displacement after the drift: carried from step to step inside the
  // region), health checks every 37 steps, a rain inserter active for part of the run, 2 threads, small chunks.
  DrumCase c = small_chunks(0.02);
  c.threads = 2;
  c.check_every = 37;
  c.euler = GENERATE(false, true);
  INFO("integrator " << (c.euler ? "Euler" : "velocity Verlet"));
  TestRain* rain = nullptr;
  c.make_inserter = [&rain]() -> std::unique_ptr<Inserter> {
    auto r = std::make_unique<TestRain>(-1e-2);
    rain = r.get();
    return r;
  };
  auto a = drum_sim(c);
  TestRain* rain_a = rain;
  auto b = drum_sim(c);
  TestRain* rain_b = rain;
  // raining from step 200 to step 260 (the window in time: active() is asked about times)
  rain_a->set_window(199.5 * a->dt(), 259.5 * a->dt());
  rain_b->set_window(199.5 * a->dt(), 259.5 * a->dt());
  REQUIRE(a->state().bodies.size() > 100);
  const std::size_t n0 = a->state().bodies.size();
  for (int k = 0; k < 1200; ++k) a->step();
  for (long long n : {1, 7, 64, 300, 500, 328}) b->steps(n);
  REQUIRE(a->step_count() == b->step_count());
  INFO("bodies " << n0 << " -> " << a->state().bodies.size() << ", rebuilds " << a->n_rebuilds());
  CHECK(a->state().bodies.size() > n0);  // the rain ran
  CHECK(a->n_rebuilds() > 5);
  CHECK(a->n_contacts() > 50);
  CHECK(a->time() == b->time());
  CHECK(bitwise_equal(a->state().bodies.x, b->state().bodies.x));
  CHECK(bitwise_equal(a->state().bodies.v, b->state().bodies.v));
  CHECK(bitwise_equal(a->state().bodies.L, b->state().bodies.L));
  CHECK(a->energies().elastic == b->energies().elastic);
}

TEST_CASE("contact history survives neighbour rebuilds", "[engine][verification]") {
  // Reference: history is carried over by key (i, j) / (wall, sphere, feature), so a run that rebuilds almost every
  // step (tiny skin) and one that rarely rebuilds give the same trajectory (here even bitwise: non-touching list
  // entries contribute nothing). If history were lost at a rebuild, the static friction of the settled bed would
  // reset and the runs would differ.
  DrumCase c;
  c.start = 0.1;
  c.skin = 2e-6;
  auto a = drum_sim(c);
  c.skin = 1.5e-3;
  auto b = drum_sim(c);
  for (int k = 0; k < 4000; ++k) {
    a->step();
    b->step();
  }
  INFO("rebuilds: " << a->n_rebuilds() << " vs " << b->n_rebuilds());
  CHECK(a->n_rebuilds() > 10 * b->n_rebuilds());
  Real worst = 0;
  for (std::size_t k = 0; k < a->state().bodies.size(); ++k)
    worst = std::max(worst, (a->state().bodies.x[k] - b->state().bodies.x[k]).norm());
  CHECK(worst < 1e-12);
}

TEST_CASE("renumbering the bodies in space order keeps every contact's history and orientation",
          "[engine][verification]") {
  // Reference: a renumbering changes which array index holds a body, not the physics. Each contact keeps its
  // history and its orientation (i is the sphere of the lower body id, whatever the indices), so a run renumbered
  // at every neighbour rebuild follows the one never renumbered, body by body (matched by id), to rounding: only
  // the order in which a body's contact forces are summed changes. Measured: the velocities agree to 1e-11 m/s
  // over these 1500 steps (the rounding differences grow slowly in the turning bed, to micrometres after 4000
  // steps). A renumbering that dropped the history jumps the difference to 1e-3 m/s at once; one that turned a
  // contact around (a tangential spring of the wrong sign) likewise.
  DrumCase c;
  c.start = 0.1;
  c.skin = 2e-5;  // frequent rebuilds: many renumberings of a loaded bed
  auto a = drum_sim(c);
  c.reorder_every = 1;
  auto b = drum_sim(c);
  const auto& ba = a->state().bodies;
  const auto& bb = b->state().bodies;
  REQUIRE(ba.size() == bb.size());
  Real worst = 0;  // largest velocity difference of a body (by id) over the run, m/s
  for (int k = 0; k < 1500; ++k) {
    a->step();
    b->step();
    for (std::size_t q = 0; q < bb.size(); ++q)
      worst = std::max(worst, (bb.v[q] - ba.v[static_cast<std::size_t>(bb.id[q])]).norm());
  }
  std::size_t moved = 0;  // bodies whose index the renumbering changed
  for (std::size_t k = 0; k < bb.size(); ++k) {
    REQUIRE(ba.id[k] == static_cast<Index>(k));  // never renumbered
    if (bb.id[k] != static_cast<Index>(k)) ++moved;
  }
  INFO("rebuilds " << b->n_rebuilds() << ", bodies renumbered " << moved << " of " << bb.size() << ", contacts "
                   << b->n_contacts() << ", largest velocity difference " << worst << " m/s");
  CHECK(b->n_rebuilds() > 500);
  CHECK(moved > bb.size() / 2);
  CHECK(b->n_contacts() > 30);
  CHECK(worst < 1e-9);
}

TEST_CASE("a contact keeps its history and orientation when a renumbering swaps its two bodies",
          "[engine][verification]") {
  // Three spheres on a floor: C pins the origin of the linked cells; A, balanced on B slightly to the -x side, rolls
  // down B's flank (a sticking contact: the tangential spring is below the Coulomb limit, so its history matters) and
  // crosses a cell boundary that B stays right of. At a rebuild during the contact A's cell comes before B's and the
  // renumbering puts A before B. Every body's contacts come in the same slot order in both runs, so the run
  // renumbered at every rebuild must equal the one never renumbered bit for bit (bodies matched by id): the contact
  // keeps its spring and its orientation (i = the sphere of the lower body id). Checked: orienting pairs by index
  // instead drops that contact's history at the swap and fails here.
  const auto run = [](int reorder_every, bool& swapped_in_contact) {
    SimulationSetup s;
    s.integrator = verlet();  // the default until a test picks another
    const Index mp = s.materials.add(material("p", 1e6, 0.3, 1000));
    s.interactions = InteractionTable(1);
    set_pair(s.interactions, 0, 0, 0.5, 0.8, 0.05);
    const Real r = 2e-3, c = 4.5e-3;
    s.shapes = {sphere_class(r, mp)};
    s.contact = model(HMCdt{});
    s.dt_rayleigh_fraction = 0.3;
    s.skin = 1e-5;  // frequent rebuilds
    s.cell_size = c;
    s.reorder_every = reorder_every;
    s.reorder_min_spheres = 0;
    s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mp));
    auto sim = std::make_unique<Simulation>(std::move(s));
    // cells of edge c from C: B and A in the same cell at first (B first: it was added first), A's cell first
    // once A is left of x = c
    const Vec3 xb(5.0e-3, 2 * c, r), d(-0.3e-3, 0, std::sqrt(4 * r * r - 0.09e-6));
    sim->add_body(0, xb, Quat::Identity(), Vec3::Zero());                  // B, id 0
    sim->add_body(0, xb + d, Quat::Identity(), Vec3::Zero());              // A, id 1
    sim->add_body(0, Vec3(0, 0, r), Quat::Identity(), Vec3::Zero());       // C, id 2
    swapped_in_contact = false;
    bool b_first = false;  // B came before A in the arrays while the two touched
    for (int k = 0; k < 3000; ++k) {
      sim->step();
      const auto cs = sim->contacts();
      const bool ab = std::any_of(cs.begin(), cs.end(), [](const ContactRecord& q) { return q.j >= 0; });
      if (ab) {
        const auto& b = sim->state().bodies;
        const auto at = [&](Index id) { return std::find(b.id.begin(), b.id.end(), id) - b.id.begin(); };
        if (at(0) < at(1)) b_first = true;
        else if (b_first) swapped_in_contact = true;
      }
    }
    const auto& b = sim->state().bodies;
    std::vector<Vec3> x(b.size());
    for (std::size_t k = 0; k < b.size(); ++k) x[static_cast<std::size_t>(b.id[k])] = b.x[k];
    return x;
  };
  bool swapped0 = false, swapped1 = false;
  const auto x0 = run(0, swapped0);
  const auto x1 = run(1, swapped1);
  CHECK(swapped1);           // the renumbered run really put A first while A and B touched
  CHECK(x0[1].x() < 4.5e-3);  // A rolled off B's flank
  CHECK(bitwise_equal(x0, x1));
}

TEST_CASE("contact history is dropped when the contact opens", "[engine][verification]") {
  // A sphere bouncing obliquely on a plane (e = 0.9, mu = 0.5): at the first touching step of the second impact the
  // tangential spring holds only that step's increment |v_t| dt, not the spring left from the first impact.
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Index mp = s.materials.add(material("p", 1e7, 0.3, 1000));
  s.interactions = InteractionTable(1);
  set_pair(s.interactions, 0, 0, 0.9, 0.5);
  const Real R = 2e-3;
  s.shapes = {sphere_class(R, mp)};
  s.contact = model(HMNone{});
  s.dt_rayleigh_fraction = 0.1;
  s.skin = 5e-3;  // the sphere stays in the candidate list between the bounces
  s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mp));
  Simulation sim(std::move(s));
  sim.add_body(0, Vec3(0, 0, R + 1e-4), Quat::Identity(), Vec3(0.05, 0, -0.3));
  int impacts = 0;
  bool touching = false;
  Real spring_at_first_step = -1, spring_max_first = 0;
  for (int k = 0; k < 200000 && impacts < 2; ++k) {
    sim.step();
    const auto cs = sim.contacts();
    const bool t = !cs.empty();
    if (t) {
      const Real sp = Vec3(cs[0].history[0], cs[0].history[1], cs[0].history[2]).norm();
      if (!touching) {
        ++impacts;
        if (impacts == 2) spring_at_first_step = sp;
      }
      if (impacts == 1) spring_max_first = std::max(spring_max_first, sp);
    }
    touching = t;
  }
  REQUIRE(impacts == 2);
  const Real vt_dt = 0.1 * sim.dt();  // |v_t| <= |v| of the slow sphere
  INFO("spring max in 1st impact " << spring_max_first << ", at the start of the 2nd " << spring_at_first_step);
  CHECK(spring_max_first > 5 * spring_at_first_step);
  CHECK(spring_at_first_step <= vt_dt);
}

TEST_CASE("drum wall geometry: frame, rim contacts, clearance", "[engine]") {
  DrumConfig d;
  d.inner_diameter = 0.1;
  d.inner_length = 0.04;
  d.plate_angle_deg = 45;
  d.rpm = 6;
  DrumWall w(d);
  CHECK(w.axis().isApprox(Vec3(0, std::sqrt(0.5), std::sqrt(0.5))));
  SphereArrays sp;
  // a sphere in the rim corner of shell and base: at s = 0.004, rho = 0.047, r = 0.005
  const Vec3 e1 = Vec3(0, std::sqrt(0.5), -std::sqrt(0.5));  // radial, down the slope
  sp.x = {0.004 * w.axis() + 0.047 * e1};
  sp.radius = {0.005};
  std::vector<WallCandidate> cand;
  w.find_candidates(sp, 0.001, cand);
  REQUIRE(cand.size() == 2);
  std::vector<WallContactGeom> g(2);
  w.set_time(1.0);
  w.evaluate(sp, cand, g);
  CHECK(g[0].touching);
  CHECK(g[0].overlap == Approx(0.002));
  CHECK(g[0].n.isApprox(-e1));
  CHECK(g[1].touching);
  CHECK(g[1].overlap == Approx(0.001));
  CHECK(g[1].n.isApprox(w.axis()));
  // shell point velocity = omega a x (p - c): |v| = omega R
  CHECK(g[0].wall_velocity.norm() == Approx(6 * 2 * kPi / 60 * 0.05));
  CHECK(w.clearance(sp.x[0]) == Approx(0.003));
}

TEST_CASE("STL wall: one contact at shared edges and vertices, same force as a plane", "[engine][verification]") {
  // A 4-triangle fan (square, centre vertex) and a sphere pressed onto the centre vertex, onto a shared edge and
  // onto a face: exactly one contact each time, with the plane's overlap and normal. A ridge (two faces at 90 deg):
  // one edge contact. A concave corner: two face contacts.
  StlTriangles m;
  m.vertices = {{0, 0, 0}, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  StlWall w(m, 0);
  SphereArrays sp;
  sp.x = {{0, 0, 0.09}, {0.5, 0, 0.09}, {0.3, -0.5, 0.09}};
  sp.radius = {0.1, 0.1, 0.1};
  std::vector<WallCandidate> cand;
  w.find_candidates(sp, 0.01, cand);
  std::vector<WallContactGeom> g(cand.size());
  w.evaluate(sp, cand, g);
  std::vector<int> n(3, 0);
  for (std::size_t k = 0; k < cand.size(); ++k)
    if (g[k].touching) {
      ++n[static_cast<std::size_t>(cand[k].sphere)];
      CHECK(g[k].overlap == Approx(0.01));
      CHECK(g[k].n.isApprox(Vec3::UnitZ()));
    }
  CHECK(n == std::vector<int>{1, 1, 1});
  // ridge along y at x = 0, z = 0.5 (roof), sphere above the ridge line
  StlTriangles ridge;
  ridge.vertices = {{-0.5, -1, 0}, {0, -1, 0.5}, {0, 1, 0.5}, {-0.5, 1, 0}, {0.5, -1, 0}, {0.5, 1, 0}};
  ridge.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  StlWall rw(ridge, 0);
  SphereArrays s2;
  s2.x = {{0, 0, 0.59}};
  s2.radius = {0.1};
  cand.clear();
  rw.find_candidates(s2, 0.01, cand);
  g.assign(cand.size(), {});
  rw.evaluate(s2, cand, g);
  int touching = 0;
  for (const auto& x : g) touching += x.touching;
  CHECK(touching == 1);
  // concave: a sphere in a valley touching both faces
  StlTriangles valley = ridge;
  for (auto& v : valley.vertices) v.z() = -v.z();
  StlWall vw(valley, 0);
  s2.x = {{0, 0, -0.5 + 0.1 * std::sqrt(2.0) - 0.005}};
  cand.clear();
  vw.find_candidates(s2, 0.01, cand);
  g.assign(cand.size(), {});
  vw.evaluate(s2, cand, g);
  touching = 0;
  for (const auto& x : g) touching += x.touching;
  CHECK(touching == 2);
}

TEST_CASE("composite of slot models equals the fused preset", "[engine]") {
  auto run = [](bool composite) {
    SimulationSetup s;
    s.integrator = verlet();  // the default until a test picks another
    const Index mp = s.materials.add(material("p", 1e7, 0.3, 1000));
    s.interactions = InteractionTable(1);
    set_pair(s.interactions, 0, 0, 0.5, 0.4, 0.2);
    s.shapes = {sphere_class(2e-3, mp)};
    if (composite) {
      auto c = std::make_unique<CompositeContactModel>();
      c->add(model(kernels::RollingCdt{}));
      c->add(model(kernels::HertzNormal{}));
      c->add(model(kernels::MindlinNoSlip{}));
      s.contact = own<ContactModel>(std::move(c));
    } else {
      s.contact = model(HMCdt{});
    }
    s.dt_rayleigh_fraction = 0.2;
    s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mp));
    auto sim = std::make_unique<Simulation>(std::move(s));
    sim->add_body(0, Vec3(0, 0, 2.1e-3), Quat::Identity(), Vec3(0.2, 0, -0.1));
    sim->add_body(0, Vec3(0.006, 0, 2.1e-3), Quat::Identity(), Vec3(-0.2, 0, -0.1));
    sim->steps(3000);
    return sim;
  };
  auto a = run(true), b = run(false);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK((a->state().bodies.x[k] - b->state().bodies.x[k]).norm() < 1e-15);
    CHECK((a->state().bodies.omega[k] - b->state().bodies.omega[k]).norm() < 1e-9);
  }
  // bad combinations
  CompositeContactModel c;
  c.add(model(kernels::MindlinNoSlip{}));
  CHECK_THROWS_AS(c.add(model(kernels::MindlinNoSlip{})), ConfigError);
  CHECK_THROWS_AS(c.add(model(HMNone{})), ConfigError);
  CHECK_THROWS_AS(c.validate(), ConfigError);
}

TEST_CASE("time step above the Rayleigh time is refused", "[engine]") {
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  s.materials.add(material("p", 1.13e7, 0.22, 1370));
  s.shapes = {sphere_class(0.575e-3, 0)};
  s.contact = model(HMNone{});
  s.dt = 1e-4;
  CHECK_THROWS_AS(Simulation(std::move(s)), ConfigError);
  SimulationSetup s2;
  s2.integrator = verlet();
  s2.materials.add(material("p", 1.13e7, 0.22, 1370));
  s2.shapes = {sphere_class(0.575e-3, 0)};
  s2.contact = model(HMNone{});
  s2.dt_rayleigh_fraction = 0.3;
  Simulation sim(std::move(s2));
  // docs/physics.md §4: T_R = 2.18e-5 s for the smallest wheat sphere, 30 % = 6.54e-6 s
  CHECK(sim.rayleigh_time() == Approx(2.18e-5).epsilon(0.01));
  CHECK(sim.dt() == Approx(6.54e-6).epsilon(0.01));
}
