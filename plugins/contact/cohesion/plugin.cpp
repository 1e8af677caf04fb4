// Cohesion slot models for `composite` contacts (docs/physics.md §10): cohesion/sjkr, the simplified JKR force per
// contact area. The law is this folder's sjkr.hpp.
#include <memory>

#include "granum/kernels/batched_contact_model.hpp"
#include "granum/laws/sjkr.hpp"
#include "granum/plugin.hpp"

namespace {

using namespace granum;
using namespace granum::kernels;

std::unique_ptr<ContactModel> make_sjkr(const ParamTable&, const BuildContext&) {
  return std::make_unique<BatchedContactModel<CohesionSjkr>>();
}

void register_all(Registrar& r) {
  r.add_contact_model("cohesion/sjkr", ContactSlot::cohesion, &make_sjkr,
                      "Simplified JKR cohesion: attraction k_c pi a^2 over the intersection circle of the touching "
                      "spheres (LIGGGHTS sjkr). Pair parameter: cohesion_energy_density (J/m^3)",
                      CohesionSjkr::options());
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_contact_cohesion", "0.1.0", "Cohesion slot models: simplified JKR (sjkr)")
