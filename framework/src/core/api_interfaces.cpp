// Key functions of the plugin interfaces: defining each virtual destructor here, out of line, puts the vtable and
// typeinfo in libgranum exactly once (ARCHITECTURE.md pitfall 6), so plugins never carry their own copies.
#include "granum/abi.hpp"
#include "granum/api/contact_model.hpp"
#include "granum/api/inserter.hpp"
#include "granum/api/integrator.hpp"
#include "granum/api/observer.hpp"
#include "granum/api/shape_generator.hpp"
#include "granum/api/wall.hpp"
#include "granum/plugin.hpp"

namespace granum {

ContactModel::~ContactModel() = default;
Real ContactModel::reach(Real) const { return 0; }
ShapeGenerator::~ShapeGenerator() = default;
Wall::~Wall() = default;
Integrator::~Integrator() = default;
Observer::~Observer() = default;
InsertionTarget::~InsertionTarget() = default;
Inserter::~Inserter() = default;
Registrar::~Registrar() = default;

const char* core_abi_tag() { return GRANUM_ABI_TAG; }

const char* to_string(ContactSlot s) {
  switch (s) {
    case ContactSlot::normal: return "normal";
    case ContactSlot::tangential: return "tangential";
    case ContactSlot::rolling: return "rolling";
    case ContactSlot::cohesion: return "cohesion";
    case ContactSlot::full: return "full";
  }
  return "?";
}

const char* to_string(Kind k) {
  switch (k) {
    case Kind::contact_model: return "contact";
    case Kind::shape: return "shape";
    case Kind::wall: return "wall";
    case Kind::integrator: return "integrator";
    case Kind::observer: return "observer";
    case Kind::inserter: return "inserter";
  }
  return "?";
}

const std::vector<Kind>& all_kinds() {
  static const std::vector<Kind> k{Kind::contact_model, Kind::shape,    Kind::wall,
                                   Kind::integrator,    Kind::observer, Kind::inserter};
  return k;
}

}  // namespace granum
