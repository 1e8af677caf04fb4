#pragma once
// Schemas of the sections the core itself owns: [simulation], [plugins], [materials.*], and the interactions.
#include "granum/scenario/scenario.hpp"

namespace granum {

const ParamSchema& simulation_schema();
const ParamSchema& plugins_schema();
const ParamSchema& checkpoint_schema();
const ParamSchema& checks_schema();
const ParamSchema& start_schema();
ParamSchema core_material_schema();
// dt = seconds (float > 0) or "rayleigh:F" (0 < F <= 1).
TimeStepSpec parse_time_step(const toml::node* node, const SourceLocation& table_where, Diagnostics& diags,
                             const OverrideMap* ov);
// duration = seconds (finite, > 0) or "auto".
DurationSpec parse_duration(const toml::node* node, const SourceLocation& table_where, Diagnostics& diags,
                            const OverrideMap* ov);
// Fills sc.materials, sc.pairs and sc.interactions.
void resolve_materials(Scenario& sc, const ParamSchema& material_schema, const ParamSchema& pair_schema,
                       Diagnostics& diags, bool check_pairs = true);

}  // namespace granum
