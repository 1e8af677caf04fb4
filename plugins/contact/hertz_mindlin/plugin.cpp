// Hertz–Mindlin (no slip) with rolling resistance, EDEM semantics (docs/physics.md §0–§2): the fused preset
// `hertz_mindlin` and its slot models for `composite` contacts.
#include <memory>

#include "granum/kernels/batched_contact_model.hpp"
#include "granum/kernels/normal_hertz.hpp"
#include "granum/kernels/rolling.hpp"
#include "granum/kernels/tangential_mindlin.hpp"
#include "granum/plugin.hpp"

namespace {

using namespace granum;
using namespace granum::kernels;

void read(const ParamTable& p, HertzNormal& n) { n.limit_force = p.boolean("limit_force"); }
void read(const ParamTable& p, MindlinNoSlip& t) { t.damping = p.boolean("tangential_damping"); }

template <class Law>
std::unique_ptr<ContactModel> make_slot(const ParamTable& p, const BuildContext&) {
  Law law;
  read(p, law);
  return std::make_unique<BatchedContactModel<Law>>(law);
}

template <class R>
std::unique_ptr<ContactModel> make_preset(const ParamTable& p) {
  Compose<HertzNormal, MindlinNoSlip, R> law;
  read(p, law.normal);
  read(p, law.tangential);
  read(p, law.rolling);
  return std::make_unique<BatchedContactModel<Compose<HertzNormal, MindlinNoSlip, R>>>(law);
}

std::unique_ptr<ContactModel> make_hertz_mindlin(const ParamTable& p, const BuildContext&) {
  const std::string& r = p.string("rolling");
  if (r == "cdt") return make_preset<RollingCdt>(p);
  if (r == "epsd") return make_preset<RollingEpsd>(p);
  return make_preset<RollingNone>(p);
}

ParamSchema preset_schema() {
  ParamSchema s = HertzNormal::options();
  merge_schema(s, MindlinNoSlip::options());
  s.push_back(ParamSpec::string("rolling", "Rolling resistance: cdt (EDEM standard, type A), epsd (type C) or none")
                  .one_of({"cdt", "epsd", "none"})
                  .def("cdt"));
  merge_schema(s, RollingCdt::options());
  merge_schema(s, RollingEpsd::options());
  return s;
}

void register_all(Registrar& r) {
  r.add_contact_model("hertz_mindlin", ContactSlot::full, &make_hertz_mindlin,
                      "Hertz-Mindlin (no slip) + rolling friction, fused in one pass (EDEM semantics). Pair "
                      "parameters: restitution, static_friction, rolling_friction.",
                      preset_schema());
  r.add_contact_model("normal/hertz", ContactSlot::normal, &make_slot<HertzNormal>,
                      "Hertz normal force with EDEM damping -2 sqrt(5/6) beta sqrt(S_n m*) v_n", HertzNormal::options());
  r.add_contact_model("tangential/mindlin_no_slip", ContactSlot::tangential, &make_slot<MindlinNoSlip>,
                      "Mindlin no-slip tangential spring S_t = 8 G* sqrt(R* delta), Coulomb cap (LIGGGHTS semantics)",
                      MindlinNoSlip::options());
  r.add_contact_model("rolling/cdt", ContactSlot::rolling, &make_slot<RollingCdt>,
                      "Constant directional torque (EDEM standard type A, or LIGGGHTS cdt)", RollingCdt::options());
  r.add_contact_model("rolling/epsd", ContactSlot::rolling, &make_slot<RollingEpsd>,
                      "Elastic-plastic spring-dashpot rolling resistance (EDEM type C / LIGGGHTS epsd)",
                      RollingEpsd::options());
  r.add_contact_model("rolling/none", ContactSlot::rolling, &make_slot<RollingNone>, "No rolling resistance", {});
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_contact_hertz_mindlin", "0.1.0",
              "Hertz-Mindlin no-slip contact with CDT/EPSD rolling friction (preset and slot models)")
