// Registers the same (kind, name) as the good plugin: loading both must fail naming both libraries.
#include "granum/plugin.hpp"

namespace {
std::unique_ptr<granum::Observer> make(const granum::ParamTable&, const granum::BuildContext&) { return nullptr; }
void register_all(granum::Registrar& r) { r.add_observer("test_counter", &make, "duplicate", {}); }
}  // namespace

GRANUM_PLUGIN(register_all, "granum_test_duplicate", "1.0", "duplicate name")
