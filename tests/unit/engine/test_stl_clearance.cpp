// StlWall::clearance: the signed distance inserters use to place particles inside an STL container. References: a
// cube (exact distances), a triangulated closed drum against the analytic drum (agreement within the chord error
// of the triangulation), an open mesh (no inside: +infinity), and Simulation::is_free inside/outside an STL drum.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "engine_test_helpers.hpp"
#include "granum/walls/stl_wall.hpp"

using namespace granum;
using namespace granum::test;

namespace {

StlTriangles cube(Real a, bool flip) {
  StlTriangles m;
  for (int k = 0; k < 8; ++k) m.vertices.push_back(a * Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1));
  // two triangles per face, outward normals
  const std::array<std::array<Index, 4>, 6> faces = {{{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                      {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  if (flip)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// A closed drum: shell of n segments along +y from y = 0 to L, and both end plates (fans around their centres).
StlTriangles drum_mesh(Real R, Real L, int n) {
  StlTriangles m;
  for (int k = 0; k < n; ++k) {
    const Real a = 2 * kPi * k / n;
    m.vertices.push_back(Vec3(R * std::cos(a), 0, R * std::sin(a)));
    m.vertices.push_back(Vec3(R * std::cos(a), L, R * std::sin(a)));
  }
  const Index c0 = static_cast<Index>(m.vertices.size());
  m.vertices.push_back(Vec3::Zero());
  m.vertices.push_back(Vec3(0, L, 0));
  for (int k = 0; k < n; ++k) {
    const Index a0 = 2 * k, a1 = 2 * k + 1, b0 = 2 * ((k + 1) % n), b1 = 2 * ((k + 1) % n) + 1;
    m.triangles.push_back({a0, b0, b1});
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({c0, b0, a0});
    m.triangles.push_back({c0 + 1, a1, b1});
  }
  return m;
}

}  // namespace

TEST_CASE("STL clearance: exact distances in a cube, either orientation, and an open mesh has no inside",
          "[engine][stl]") {
  for (bool flip : {false, true}) {
    StlWall w(cube(0.1, flip), 0);
    REQUIRE(w.closed());
    CHECK(w.clearance(Vec3(0.05, 0.05, 0.05)) == Approx(0.05));
    CHECK(w.clearance(Vec3(0.01, 0.05, 0.06)) == Approx(0.01));
    CHECK(w.clearance(Vec3(0.15, 0.05, 0.05)) == Approx(-0.05));
    CHECK(w.clearance(Vec3(0.2, 0.2, 0.2)) == Approx(-std::sqrt(3.0) * 0.1));
  }
  StlTriangles open = cube(0.1, false);
  open.triangles.resize(10);  // one face missing
  StlWall w(open, 0);
  CHECK_FALSE(w.closed());
  CHECK(std::isinf(w.clearance(Vec3(0.05, 0.05, 0.05))));
}

TEST_CASE("STL clearance of a triangulated drum agrees with the analytic drum", "[engine][stl]") {
  const Real R = 0.075, L = 0.05;
  const int n = 96;
  StlWall w(drum_mesh(R, L, n), 0);
  REQUIRE(w.closed());
  DrumConfig d;
  d.inner_diameter = 2 * R;
  d.inner_length = L;
  d.plate_angle_deg = 90;  // axis +y from the base centre at the origin
  DrumWall analytic(d);
  const Real chord = R * (1 - std::cos(kPi / n));  // largest gap between the polygon and the circle
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<Real> u(-1, 1);
  int inside = 0, outside = 0;
  Real worst = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec3 x(1.2 * R * u(rng), 0.5 * L + 0.7 * L * u(rng), 1.2 * R * u(rng));
    const Real a = analytic.clearance(x), s = w.clearance(x);
    if (a > chord) {
      ++inside;
      worst = std::max(worst, std::abs(a - s));
    } else if (a < -chord) {
      ++outside;
      CHECK(s < 0);
    }
  }
  INFO("inside " << inside << ", outside " << outside << ", worst |difference| inside " << worst << " m (chord error "
                 << chord << " m)");
  CHECK(inside > 100);
  CHECK(outside > 50);
  CHECK(worst <= chord * 1.01);
}

TEST_CASE("is_free places particles only inside a closed STL drum", "[engine][stl]") {
  SimulationSetup s;
  const Index mp = s.materials.add(material("p", 1e6, 0.3, 1000));
  s.interactions = InteractionTable(1);
  set_pair(s.interactions, 0, 0, 0.5, 0.3);
  s.shapes = {sphere_class(2e-3, mp)};
  s.contact = model(HMNone{});
  s.integrator = verlet();
  s.dt_rayleigh_fraction = 0.3;
  s.walls.push_back(own<Wall>(std::make_unique<StlWall>(drum_mesh(0.05, 0.02, 64), mp)));
  Simulation sim(std::move(s));
  CHECK(sim.is_free(0, Vec3(0, 0.01, 0), Quat::Identity()));
  CHECK_FALSE(sim.is_free(0, Vec3(0, 0.01, 0.049), Quat::Identity()));  // crosses the shell
  CHECK_FALSE(sim.is_free(0, Vec3(0, 0.01, 0.08), Quat::Identity()));   // outside
  CHECK_FALSE(sim.is_free(0, Vec3(0, -0.01, 0), Quat::Identity()));     // behind the base
}

TEST_CASE("a closed rotating STL mesh presents the drum frame of the analytic drum", "[engine][stl]") {
  const Real R = 0.03, L = 0.016;
  Motion m;
  m.type = Motion::Type::rotation;
  m.axis = Vec3::UnitY();
  m.omega = 1.2;
  StlWall w(drum_mesh(R, L, 96), 0, m);
  const Wall::Frame f = w.frame();
  CHECK(f.origin.isZero(1e-12));
  CHECK(f.axis.isApprox(Vec3::UnitY()));
  CHECK(f.radius == Approx(R));
  CHECK(f.length == Approx(L));
  w.set_time(3.0);  // turning about its own axis: the frame stays
  CHECK(w.frame().origin.isZero(1e-12));
  CHECK(w.frame().axis.isApprox(Vec3::UnitY()));
  StlWall still(drum_mesh(R, L, 96), 0);  // not rotating: not taken as a drum
  CHECK(still.frame().radius == 0);
}
