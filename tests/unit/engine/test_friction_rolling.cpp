// Verification (4) clump and sphere on an inclined plane, rolling resistance; (5) clump mass properties and free
// rotation.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "engine_test_helpers.hpp"

using namespace granum;
using namespace granum::test;

namespace {

// Gravity tilted by theta about y: equivalent to a plane inclined by theta (downhill = +x).
Vec3 tilted_gravity(Real theta) { return 9.81 * Vec3(std::sin(theta), 0, -std::cos(theta)); }

struct Incline {
  Real disp = 0;   // downhill displacement between t1 and t2
  Real accel = 0;  // mean downhill acceleration between t1 and t2
  Real spin = 0;   // |omega| at t2
};

template <class Law>
Incline incline(Real tan_theta, bool clump, Law law, Real mu_s, Real mu_r, Real t1 = 0.1, Real t2 = 0.3) {
  const Real R = 2e-3;
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Index mp = s.materials.add(material("p", 5e6, 0.25, 1500));
  const Index mw = s.materials.add(material("w", 7e10, 0.3, 7800));
  s.interactions = InteractionTable(2);
  for (Index a = 0; a < 2; ++a)
    for (Index b = 0; b < 2; ++b) set_pair(s.interactions, a, b, 0.3, mu_s, mu_r);
  if (clump) {
    // three overlapping spheres in a flat triangle: rests on three contacts, cannot roll
    s.shapes = {clump_class({Vec3(0, 0, 0), Vec3(3e-3, 0, 0), Vec3(1.5e-3, 2.6e-3, 0)}, {R, R, R}, mp)};
  } else {
    s.shapes = {sphere_class(R, mp)};
  }
  s.contact = model(law);
  const Real th = std::atan(tan_theta);
  s.gravity = tilted_gravity(th);
  s.dt_rayleigh_fraction = 0.2;
  s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mw));
  Simulation sim(std::move(s));
  // the body frame is principal; put the flat triangle (its largest moment axis) along z
  Quat q = Quat::Identity();
  if (clump) {
    // principal axis of the largest moment is the triangle's normal: rotate body z onto world z (it already is,
    // up to the ordering of the principal moments: the largest is the third axis)
    q = Quat::Identity();
  }
  sim.add_body(0, Vec3(0, 0, R + 1e-6), q, Vec3::Zero());
  Incline r;
  const auto& b = sim.state().bodies;
  const long long n1 = static_cast<long long>(t1 / sim.dt()), n2 = static_cast<long long>(t2 / sim.dt());
  sim.steps(n1);
  const Real x1 = b.x[0].x(), v1 = b.v[0].x();
  sim.steps(n2 - n1);
  r.disp = b.x[0].x() - x1;
  r.accel = (b.v[0].x() - v1) / ((n2 - n1) * sim.dt());
  r.spin = b.omega[0].norm();
  return r;
}

}  // namespace

TEST_CASE("3-sphere clump on an incline: at rest below tan(theta) = mu_s, slides above", "[engine][verification]") {
  // Reference: Coulomb: static for tan(theta) < mu_s; sliding block a = g (sin(theta) - mu_s cos(theta))
  // (docs/physics.md §5.2). Criterion: < 1 um creep over 0.2 s when static; a within 2 % when sliding.
  const Real mu = 0.3;
  const Incline stay = incline(0.25, true, HMNone{}, mu, 0);
  INFO("static: displacement " << stay.disp << " m");
  CHECK(std::abs(stay.disp) < 1e-6);
  const Incline slide = incline(0.35, true, HMNone{}, mu, 0);
  const Real th = std::atan(0.35);
  const Real a = 9.81 * (std::sin(th) - mu * std::cos(th));
  INFO("sliding: a = " << slide.accel << " (ref " << a << "), spin " << slide.spin);
  CHECK(slide.accel == Approx(a).epsilon(0.02));
  CHECK(slide.spin < 1e-3);
}

TEST_CASE("sphere with rolling/cdt on an incline: stays for tan(theta) < mu_r, rolls above", "[engine][verification]") {
  // Reference: EDEM CDT with lever R (docs/physics.md §5.2): a sphere rolling without slip accelerates at
  // a = (5/7) g (sin(theta) - mu_r cos(theta)); below tan(theta) = mu_r the torque holds it (with the CDT chatter of
  // §2.4, amplitude mu_r F_n R dt / I: CDT has no restoring torque, so it creeps at the chatter scale
  // Delta v ~ mu_r g R dt / (1.4 R) ~ 3e-5 m/s here). Criteria: creep < 0.1 mm over 0.2 s (the rolling sphere
  // covers ~30 mm), a within 2 %. rolling/epsd has a restoring spring: creep < 2 um.
  HMCdt law;
  law.rolling.lever_radius = true;
  const Real mur = 0.2;
  const Incline stay = incline(0.15, false, law, 0.6, mur);
  INFO("static (cdt): displacement " << stay.disp);
  CHECK(std::abs(stay.disp) < 1e-4);
  const Incline hold = incline(0.15, false, HMEpsd{}, 0.6, mur);
  INFO("static (epsd): displacement " << hold.disp);
  CHECK(std::abs(hold.disp) < 2e-6);
  const Incline roll = incline(0.3, false, law, 0.6, mur);
  const Real th = std::atan(0.3);
  const Real a = 5.0 / 7.0 * 9.81 * (std::sin(th) - mur * std::cos(th));
  INFO("rolling: a = " << roll.accel << " (ref " << a << ")");
  CHECK(roll.accel == Approx(a).epsilon(0.02));
  // without rolling friction it rolls at (5/7) g sin(theta) (no slip for tan(theta) < 3.5 mu_s)
  const Incline free = incline(0.15, false, HMNone{}, 0.6, 0);
  CHECK(free.accel == Approx(5.0 / 7.0 * 9.81 * std::sin(std::atan(0.15))).epsilon(0.02));
}

TEST_CASE("rolling deceleration on a flat plane: a = -(5/7) mu_r g", "[engine][verification]") {
  // Reference: docs/physics.md §5.2: mu_r = 0.36 -> 2.52 m/s^2; from 0.5 m/s it stops after 0.198 s. Lever "com" (the
  // EDEM default: |contact point - COM| = R - delta/2). Criterion: velocity at 0.1 s within 2 %, then at rest.
  const Real R = 2e-3, mur = 0.36;
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Index mp = s.materials.add(material("p", 5e6, 0.25, 1500));
  s.interactions = InteractionTable(1);
  set_pair(s.interactions, 0, 0, 0.3, 0.5, mur);
  s.shapes = {sphere_class(R, mp)};
  s.contact = model(HMCdt{});
  s.dt_rayleigh_fraction = 0.2;
  s.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), mp));
  Simulation sim(std::move(s));
  sim.add_body(0, Vec3(0, 0, R - 2e-7), Quat::Identity(), Vec3::Zero());
  sim.steps(static_cast<long long>(0.01 / sim.dt()));  // settle vertically
  sim.set_body_velocity(0, Vec3(0.5, 0, 0), Vec3(0, 0.5 / R, 0));
  const Real t0 = sim.time();
  while (sim.time() < t0 + 0.1) sim.step();
  const Real v = sim.state().bodies.v[0].x();
  const Real ref = 0.5 - 5.0 / 7.0 * mur * 9.81 * (sim.time() - t0);
  INFO("v(0.1 s) = " << v << " ref " << ref);
  CHECK(v == Approx(ref).epsilon(0.02));
  while (sim.time() < t0 + 0.3) sim.step();
  CHECK(std::abs(sim.state().bodies.v[0].x()) < 2e-3);
}

TEST_CASE("clump of two overlapping equal spheres: union mass and axial inertia", "[engine][verification]") {
  // Reference: exact union of two spheres (r, centre distance d): V = 2 (4/3 pi r^3) - pi (4r + d)(2r - d)^2 / 12;
  // axial inertia by exact integration of discs, I = rho pi/2 int a(z)^4 dz. Criterion: 1 % (test 5).
  const Real r = 1e-3, d = 1.2e-3, rho = 1000;
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  s.materials.add(material("p", 1e7, 0.3, rho));
  s.shapes = {clump_class({Vec3(-0.5 * d, 0, 0), Vec3(0.5 * d, 0, 0)}, {r, r}, 0)};
  s.contact = model(HMNone{});
  s.dt = 1e-6;
  Simulation sim(std::move(s));
  const auto& e = sim.shapes()[0];
  const Real V = 2 * 4.0 / 3.0 * kPi * r * r * r - kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0;
  Real I = 0;
  const int n = 200000;
  const Real z0 = -0.5 * d - r, z1 = 0.5 * d + r, h = (z1 - z0) / n;
  for (int k = 0; k < n; ++k) {
    const Real z = z0 + (k + 0.5) * h;
    const Real zc = z < 0 ? -0.5 * d : 0.5 * d;  // the nearer centre gives the larger disc
    const Real a2 = r * r - (z - zc) * (z - zc);
    if (a2 > 0) I += 0.5 * kPi * rho * a2 * a2 * h;
  }
  CHECK(e.volume == Approx(V).epsilon(0.01));
  CHECK(e.mass == Approx(rho * V).epsilon(0.01));
  CHECK(e.inertia.minCoeff() == Approx(I).epsilon(0.01));
  // recentred: centres symmetric about the COM along the long (smallest-moment) axis
  CHECK(e.shape.offsets[0].norm() == Approx(0.5 * d).epsilon(1e-6));
}

TEST_CASE("free rotation of an asymmetric clump conserves energy and angular momentum", "[engine][verification]") {
  // Reference: torque-free rigid body: L (world) constant, E = 1/2 L.omega constant, omega precesses (Euler's
  // equations). Criterion: L to 1e-12, E to 1e-6 relative over 0.2 s with omega changing direction.
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  s.materials.add(material("p", 1e5, 0.3, 1000));
  s.shapes = {clump_class({Vec3(0, 0, 0), Vec3(2e-3, 0, 0), Vec3(0, 1.5e-3, 0), Vec3(0, 0, 1.2e-3)},
                          {1e-3, 0.8e-3, 0.6e-3, 0.5e-3}, 0)};
  s.contact = model(HMNone{});
  s.gravity = Vec3::Zero();
  s.dt = 2e-5;
  for (bool use_euler : {false, true}) {
    SimulationSetup s2;
    s2.materials = s.materials;
    s2.shapes = s.shapes;
    s2.contact = model(HMNone{});
    s2.gravity = Vec3::Zero();
    s2.dt = s.dt;
    s2.integrator = use_euler ? euler() : verlet();
    Simulation sim(std::move(s2));
    sim.add_body(0, Vec3::Zero(), Quat(Eigen::AngleAxis<Real>(0.3, Vec3(1, 2, 3).normalized())), Vec3::Zero());
    sim.set_body_velocity(0, Vec3::Zero(), Vec3(40, 15, -25));
    const Vec3 L0 = sim.state().bodies.L[0];
    const Vec3 w0 = sim.state().bodies.omega[0];
    const Real e0 = sim.energies().rotational;
    Real worst = 0, turn = 0;
    for (int k = 0; k < 10000; ++k) {
      sim.step();
      worst = std::max(worst, std::abs(sim.energies().rotational - e0) / e0);
      turn = std::max(turn, (sim.state().bodies.omega[0] - w0).norm() / w0.norm());
    }
    INFO((use_euler ? "euler" : "verlet") << ": energy error " << worst << ", omega change " << turn);
    CHECK((sim.state().bodies.L[0] - L0).norm() <= 1e-12 * L0.norm());
    CHECK(worst < 1e-6);
    CHECK(turn > 0.1);
  }
}

TEST_CASE("the integrators' grouped rotation equals the one-body rotation bit for bit", "[engine][integrator]") {
  // (to rounding with FMA contraction.) Reference: rotate_body, the per-body midpoint rotation. The integrators take the rotation stage by stage over
  // groups of bodies (for speed); each body must still get exactly rotate_body's operations, whatever its place in a
  // group, with isotropic and asymmetric bodies mixed and a body count that is not a multiple of the group size.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<Real> u(-1, 1);
  BodyArrays b;
  const std::size_t n = 13;
  for (std::size_t k = 0; k < n; ++k) {
    b.x.emplace_back(u(rng), u(rng), u(rng));
    b.v.emplace_back(u(rng), u(rng), u(rng));
    b.q.push_back(Quat(u(rng), u(rng), u(rng), u(rng)).normalized());
    const Vec3 I = k % 3 == 0 ? Vec3::Constant(2e-10) : Vec3(1e-10, 2e-10 + 1e-11 * k, 3e-10);
    b.inertia.push_back(I);
    b.mass.push_back(1e-4);
    b.L.push_back(I.cwiseProduct(Vec3(u(rng), u(rng), u(rng)) * 50.0));
    b.omega.push_back(Vec3::Zero());
    b.force.push_back(1e-4 * Vec3(u(rng), u(rng), u(rng)));
    b.torque.push_back(1e-8 * Vec3(u(rng), u(rng), u(rng)));
  }
  const Real dt = 1e-5;
  for (bool use_euler : {true, false}) {
    BodyArrays got = b;
    if (use_euler) EulerIntegrator().post_force(got, dt, 0, n);
    else VelocityVerletIntegrator().pre_force(got, dt, 0, n);
    const Real kick = use_euler ? dt : 0.5 * dt;
    for (std::size_t k = 0; k < n; ++k) {
      Quat q = b.q[k];
      const Vec3 L = b.L[k] + b.torque[k] * kick;
      const Vec3 w = rotate_body(q, b.inertia[k], L, dt);
      INFO((use_euler ? "euler" : "verlet") << ", body " << k);
      CHECK(got.L[k] == L);
#if defined(__FMA__)
      // with FMA contraction (-march=native) the compiler may fuse the grouped and the one-body code differently
      CHECK((got.q[k].coeffs() - q.coeffs()).norm() <= 1e-14);
      CHECK((got.omega[k] - w).norm() <= 1e-13 * w.norm());
#else
      CHECK(got.q[k].coeffs() == q.coeffs());
      CHECK(got.omega[k] == w);
#endif
    }
  }
}
