// integrator/euler: EDEM's first-order (semi-implicit) Euler; rotation by angular momentum + quaternions.
#include <memory>

#include "granum/integrators/euler_integrator.hpp"
#include "granum/plugin.hpp"

namespace {
std::unique_ptr<granum::Integrator> make(const granum::ParamTable&, const granum::BuildContext&) {
  return std::make_unique<granum::EulerIntegrator>();
}
void register_all(granum::Registrar& r) {
  r.add_integrator("euler", &make, "First-order semi-implicit Euler (EDEM default): v += F/m dt, x += v dt", {});
}
}  // namespace

GRANUM_PLUGIN(register_all, "granum_integrator_euler", "0.1.0", "Euler time integration")
