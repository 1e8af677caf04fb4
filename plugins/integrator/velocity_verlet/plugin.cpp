// integrator/velocity_verlet: second-order kick-drift-kick; rotation by angular momentum + quaternions.
#include <memory>

#include "granum/integrators/velocity_verlet_integrator.hpp"
#include "granum/plugin.hpp"

namespace {
std::unique_ptr<granum::Integrator> make(const granum::ParamTable&, const granum::BuildContext&) {
  return std::make_unique<granum::VelocityVerletIntegrator>();
}
void register_all(granum::Registrar& r) {
  r.add_integrator("velocity_verlet", &make, "Second-order velocity Verlet (kick-drift-kick)", {});
}
}  // namespace

GRANUM_PLUGIN(register_all, "granum_integrator_velocity_verlet", "0.1.0", "Velocity-Verlet time integration")
