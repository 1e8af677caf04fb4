#pragma once
// The bodies an inserter/list places: read from the scenario's [[inserters.NAME.bodies]] tables or from a CSV file,
// each with the place it came from so that a bad body is reported at its own line.
#include <filesystem>
#include <string>
#include <vector>

#include "granum/core/types.hpp"
#include "granum/diagnostics.hpp"
#include "granum/params.hpp"

namespace granum::list_inserter {

struct BodySpec {
  std::string label;  // class label within the generator; empty: the generator's only class
  Vec3 x = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 v = Vec3::Zero(), omega = Vec3::Zero();
  SourceLocation where;  // the body's table, or its CSV row
  std::string key;       // inserters.NAME.bodies[k] or the file's row
};

// The schema of one [[inserters.NAME.bodies]] table.
ParamSchema body_fields();
// Bodies of the scenario's tables; `key` is the bodies list's dotted path.
std::vector<BodySpec> bodies_from_tables(const std::vector<std::shared_ptr<ParamTable>>& tables, const std::string& key);
// Bodies of a CSV file: columns x, y, z (m) required; class, qw qx qy qz, vx vy vz (m/s), wx wy wz (rad/s) optional.
// A malformed file or cell throws ConfigError at its line and column.
std::vector<BodySpec> bodies_from_csv(const std::filesystem::path& file, const SourceLocation& where, const std::string& key);

}  // namespace granum::list_inserter
