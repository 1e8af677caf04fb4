#include "granum/params.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace granum {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::real: return "float";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "boolean";
    case ParamType::string: return "string";
    case ParamType::vec3: return "array of 3 floats";
    case ParamType::real_list: return "array of floats";
    case ParamType::string_list: return "array of strings";
    case ParamType::table: return "table";
    case ParamType::table_list: return "array of tables";
  }
  return "?";
}

namespace {
ParamSpec make(std::string name, ParamType type, std::string unit, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = type;
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

std::string number(Real v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:g}", v);
}
}  // namespace

ParamSpec ParamSpec::real(std::string n, std::string u, std::string d) { return make(n, ParamType::real, u, d); }
ParamSpec ParamSpec::integer(std::string n, std::string d) { return make(n, ParamType::integer, "", d); }
ParamSpec ParamSpec::boolean(std::string n, std::string d) { return make(n, ParamType::boolean, "-", d); }
ParamSpec ParamSpec::string(std::string n, std::string d) { return make(n, ParamType::string, "-", d); }
ParamSpec ParamSpec::vec3(std::string n, std::string u, std::string d) { return make(n, ParamType::vec3, u, d); }
ParamSpec ParamSpec::real_list(std::string n, std::string u, std::string d) {
  return make(n, ParamType::real_list, u, d);
}
ParamSpec ParamSpec::string_list(std::string n, std::string d) { return make(n, ParamType::string_list, "-", d); }
ParamSpec ParamSpec::table(std::string n, std::string d, std::vector<ParamSpec> f) {
  auto s = make(n, ParamType::table, "-", d);
  s.fields = std::move(f);
  return s;
}
ParamSpec ParamSpec::table_list(std::string n, std::string d, std::vector<ParamSpec> f) {
  auto s = make(n, ParamType::table_list, "-", d);
  s.fields = std::move(f);
  return s;
}

std::string ParamSpec::default_str() const {
  struct V {
    std::string operator()(std::monostate) const { return ""; }
    std::string operator()(Real v) const { return number(v); }
    std::string operator()(long long v) const { return std::to_string(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return "\"" + v + "\""; }
    std::string operator()(const Vec3& v) const {
      return fmt::format("[{}, {}, {}]", number(v.x()), number(v.y()), number(v.z()));
    }
    std::string operator()(const std::vector<Real>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
      return s + "]";
    }
    std::string operator()(const std::vector<std::string>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
      return s + "]";
    }
    std::string operator()(const std::shared_ptr<ParamTable>&) const { return "{…}"; }
    std::string operator()(const std::vector<std::shared_ptr<ParamTable>>&) const { return "[…]"; }
  };
  if (required()) return "(required)";
  if (std::holds_alternative<std::monostate>(default_value)) return "(optional)";
  return std::visit(V{}, default_value);
}

std::string ParamSpec::range_str() const {
  if (!refers_to.empty()) return "a [" + refers_to + ".NAME] of the scenario";
  if (!choices.empty()) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + ("\"" + choices[i] + "\"");
    return s;
  }
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (!lo && !hi) return "";
  if (lo && hi) {
    return fmt::format("{}{}, {}{}", min_exclusive ? "(" : "[", number(min), number(max), max_exclusive ? ")" : "]");
  }
  if (lo) return fmt::format("{} {}", min_exclusive ? ">" : ">=", number(min));
  return fmt::format("{} {}", max_exclusive ? "<" : "<=", number(max));
}

// ---- ParamTable --------------------------------------------------------------------------------------------

bool ParamTable::has(const std::string& name) const {
  auto it = values_.find(name);
  return it != values_.end() && !std::holds_alternative<std::monostate>(it->second);
}

const ParamValue& ParamTable::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || std::holds_alternative<std::monostate>(it->second)) {
    throw std::logic_error("parameter '" + key_path(name) + "' read but not set (not in the schema, or optional)");
  }
  return it->second;
}

template <class T>
static const T& as(const ParamValue& v, const std::string& path) {
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw std::logic_error("parameter '" + path + "' read with the wrong type");
}

Real ParamTable::real(const std::string& n) const {
  const auto& v = get(n);
  if (const long long* i = std::get_if<long long>(&v)) return static_cast<Real>(*i);
  return as<Real>(v, key_path(n));
}
long long ParamTable::integer(const std::string& n) const { return as<long long>(get(n), key_path(n)); }
bool ParamTable::boolean(const std::string& n) const { return as<bool>(get(n), key_path(n)); }
const std::string& ParamTable::string(const std::string& n) const { return as<std::string>(get(n), key_path(n)); }
Vec3 ParamTable::vec3(const std::string& n) const { return as<Vec3>(get(n), key_path(n)); }
const std::vector<Real>& ParamTable::real_list(const std::string& n) const {
  return as<std::vector<Real>>(get(n), key_path(n));
}
const std::vector<std::string>& ParamTable::string_list(const std::string& n) const {
  return as<std::vector<std::string>>(get(n), key_path(n));
}
const ParamTable& ParamTable::table(const std::string& n) const {
  return *as<std::shared_ptr<ParamTable>>(get(n), key_path(n));
}
const std::vector<std::shared_ptr<ParamTable>>& ParamTable::table_list(const std::string& n) const {
  return as<std::vector<std::shared_ptr<ParamTable>>>(get(n), key_path(n));
}

SourceLocation ParamTable::where(const std::string& name) const {
  auto it = locations_.find(name);
  return it != locations_.end() ? it->second : where_;
}

std::string ParamTable::key_path(const std::string& name) const { return path_.empty() ? name : path_ + "." + name; }

void ParamTable::fail(const std::string& name, const std::string& message) const {
  throw ConfigError(where(name), key_path(name), message);
}

void ParamTable::set(const std::string& name, ParamValue v, SourceLocation where) {
  values_[name] = std::move(v);
  locations_[name] = std::move(where);
}

}  // namespace granum
