#pragma once
// Parameter schemas. Every factory declares its parameters once (name, type, unit, default, range or choices, doc);
// that one schema validates scenarios, prints `granum plugins show` and generates docs/reference.md.
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "granum/core/types.hpp"
#include "granum/diagnostics.hpp"
#include "granum/export.hpp"

namespace granum {

enum class ParamType { real, integer, boolean, string, vec3, real_list, string_list, table, table_list };
GRANUM_API const char* to_string(ParamType t);

class ParamTable;
using ParamValue = std::variant<std::monostate, Real, long long, bool, std::string, Vec3, std::vector<Real>,
                                std::vector<std::string>, std::shared_ptr<ParamTable>,
                                std::vector<std::shared_ptr<ParamTable>>>;

struct GRANUM_API ParamSpec {
  std::string name;
  ParamType type = ParamType::real;
  std::string unit;  // SI unit, "" for dimensionless, "-" for not a number
  std::string doc;   // one line
  ParamValue default_value;  // monostate = required (unless `optional_`)
  bool optional_ = false;    // may be absent without a default (the factory checks `has`)
  Real min = -std::numeric_limits<Real>::infinity();
  Real max = std::numeric_limits<Real>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string> choices;  // allowed strings, for ParamType::string
  std::vector<ParamSpec> fields;     // schema of a nested table (ParamType::table / table_list)
  bool open_fields = false;          // nested table accepts any keys (validated elsewhere)
  std::string refers_to;             // a string naming a table of this scenario section ("walls", "shapes"):
                                     // `granum check` refuses a name that is not there

  bool required() const { return std::holds_alternative<std::monostate>(default_value) && !optional_; }
  std::string default_str() const;
  std::string range_str() const;

  // Builders: ParamSpec::real("inner_diameter", "m", "Inner diameter of the shell").positive().def(0.15)
  static ParamSpec real(std::string name, std::string unit, std::string doc);
  static ParamSpec integer(std::string name, std::string doc);
  static ParamSpec boolean(std::string name, std::string doc);
  static ParamSpec string(std::string name, std::string doc);
  static ParamSpec vec3(std::string name, std::string unit, std::string doc);
  static ParamSpec real_list(std::string name, std::string unit, std::string doc);
  static ParamSpec string_list(std::string name, std::string doc);
  static ParamSpec table(std::string name, std::string doc, std::vector<ParamSpec> fields);
  static ParamSpec table_list(std::string name, std::string doc, std::vector<ParamSpec> fields);
  ParamSpec& def(ParamValue v) { default_value = std::move(v); return *this; }
  // Exact overloads: without them def(0.15) would pick def(int) (a standard conversion beats the conversion to
  // the variant) and def(true) would store an integer.
  ParamSpec& def(double v) { default_value = static_cast<Real>(v); return *this; }
  ParamSpec& def(bool v) { default_value = v; return *this; }
  ParamSpec& def(int v) { default_value = static_cast<long long>(v); return *this; }
  ParamSpec& def(long long v) { default_value = v; return *this; }
  ParamSpec& def(const char* v) { default_value = std::string(v); return *this; }
  ParamSpec& opt() { optional_ = true; return *this; }
  ParamSpec& positive() { min = 0; min_exclusive = true; return *this; }
  ParamSpec& non_negative() { min = 0; min_exclusive = false; return *this; }
  ParamSpec& range(Real lo, Real hi) { min = lo; max = hi; min_exclusive = max_exclusive = false; return *this; }
  ParamSpec& above(Real lo) { min = lo; min_exclusive = true; return *this; }
  ParamSpec& at_most(Real hi) { max = hi; max_exclusive = false; return *this; }
  ParamSpec& below(Real hi) { max = hi; max_exclusive = true; return *this; }
  ParamSpec& one_of(std::vector<std::string> c) { choices = std::move(c); return *this; }
  ParamSpec& any_fields() { open_fields = true; return *this; }
  ParamSpec& names_a(std::string section) { refers_to = std::move(section); return *this; }
};

using ParamSchema = std::vector<ParamSpec>;

// Validated parameter values of one table, with defaults filled in. Built by the core from TOML against a schema;
// a plugin only reads it. Reading a name that is not in the schema is a programming error (throws logic_error).
class GRANUM_API ParamTable {
 public:
  ParamTable() = default;
  ParamTable(std::string path, SourceLocation where) : path_(std::move(path)), where_(std::move(where)) {}

  bool has(const std::string& name) const;
  Real real(const std::string& name) const;
  long long integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;
  Vec3 vec3(const std::string& name) const;
  const std::vector<Real>& real_list(const std::string& name) const;
  const std::vector<std::string>& string_list(const std::string& name) const;
  const ParamTable& table(const std::string& name) const;
  const std::vector<std::shared_ptr<ParamTable>>& table_list(const std::string& name) const;

  // Where the value (or the table itself, for defaults) came from, and its dotted path — for errors raised by the
  // factory after schema validation (e.g. a cross-check between two parameters).
  SourceLocation where(const std::string& name) const;
  std::string key_path(const std::string& name) const;
  const SourceLocation& where() const { return where_; }
  const std::string& path() const { return path_; }
  // A ConfigError at the location of `name`.
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

  void set(const std::string& name, ParamValue v, SourceLocation where);
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& get(const std::string& name) const;
  std::string path_;
  SourceLocation where_;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, SourceLocation> locations_;
};

}  // namespace granum
