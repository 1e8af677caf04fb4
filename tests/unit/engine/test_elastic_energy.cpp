// The elastic energy stored in the contact springs (ContactOut::energy -> SimView::elastic_energy). Reference: for
// an elastic (e = 1), frictionless head-on collision kinetic + elastic energy is conserved at EVERY step, inside
// the collision too, to O((dt/t_c)^2) with velocity Verlet; Hertz stores (2/5) F delta, the linear spring
// (1/2) F delta. A law that forgot its energy would show the kinetic dip (about 100 % at maximum compression).
#include <catch2/catch.hpp>

#include <cmath>

#include "engine_test_helpers.hpp"
#include "granum/engine/time_step.hpp"
#include "granum/laws/linear_coulomb.hpp"
#include "granum/kernels/mixing.hpp"

using namespace granum;
using namespace granum::test;

namespace {

using Linear = kernels::Compose<kernels::LinearSpringDashpot, kernels::LinearCoulomb, kernels::RollingNone>;

template <class Law>
void check_conservation(Law law, const char* name) {
  SimulationSetup s;
  s.integrator = verlet();  // the default until a test picks another
  const Index mp = s.materials.add(material("p", 1e7, 0.3, 1000));
  s.interactions = InteractionTable(1);
  set_pair(s.interactions, 0, 0, 1.0, 0.0);
  const Real R = 0.005, v = 0.5;
  s.shapes = {sphere_class(R, mp)};
  s.contact = model<Law>(std::move(law));
  s.gravity = Vec3::Zero();
  const Real m = 1000 * 4.0 / 3.0 * kPi * R * R * R;
  const Real tc = hertz_collision_time(0.5 * m, 0.5 * R, kernels::effective_youngs(s.materials[0], s.materials[0]), 2 * v);
  s.dt = tc / 200;
  s.integrator = verlet();
  Simulation sim(std::move(s));
  sim.add_body(0, Vec3(-R - 1e-4, 0, 0), Quat::Identity(), Vec3(v, 0, 0));
  sim.add_body(0, Vec3(R + 1e-4, 0, 0), Quat::Identity(), Vec3(-v, 0, 0));
  const Real e0 = sim.energies().mechanical();
  Real worst = 0, peak_elastic = 0;
  int touching = 0;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    const Energies e = sim.energies();
    if (sim.n_contacts() > 0) ++touching;
    peak_elastic = std::max(peak_elastic, e.elastic);
    worst = std::max(worst, std::abs(e.mechanical() - e0) / e0);
  }
  INFO(name << ": steps in contact " << touching << ", peak elastic / E0 " << peak_elastic / e0
            << ", worst |E - E0| / E0 " << worst);
  CHECK(touching > 50);
  CHECK(peak_elastic > 0.9 * e0);  // nearly all the kinetic energy is stored at maximum compression
  CHECK(worst < 2e-3);
  CHECK(sim.energies().elastic == 0);  // apart again
}

}  // namespace

TEST_CASE("elastic energy: kinetic + elastic is conserved through an elastic collision", "[engine][verification]") {
  check_conservation(HMNone{}, "Hertz");
  Linear lin;
  lin.normal.collision_time = 4e-4;
  check_conservation(lin, "linear spring");
}
