#pragma once
// A plugin's settings as a plain struct whose fields are bound to their parameter specs: each parameter is declared
// once, next to the field it fills, instead of declared in the schema and then fetched again by its name.
//
//   struct Settings { Real interval = 0; std::string file; std::optional<Real> limit; };
//   const SettingsSchema<Settings>& schema() {
//     static const auto s = SettingsSchema<Settings>()
//         .field(&Settings::interval, ParamSpec::real("interval", "s", "Time between rows").positive().def(0.01))
//         .field(&Settings::file, ParamSpec::string("file", "CSV file name").def("out.csv"))
//         .field(&Settings::limit, ParamSpec::real("limit", "J", "Stop above this energy").opt());
//     return s;
//   }
//   r.add_observer("mine", &make, "doc", schema().specs());     // registers the schema
//   const Settings s = schema().read(params);                   // in the factory: every field from its key
//
// A field's C++ type must be the spec's type (Real: real, long long or int: integer, bool: boolean, std::string:
// string, Vec3: vec3, std::vector<Real>: real_list, std::vector<std::string>: string_list); a field for an optional
// parameter (.opt(), no default) is a std::optional of that type and stays empty when the key is absent. A
// mismatch is a programming error of the plugin: std::logic_error when the schema is built, at registration.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "granum/params.hpp"

namespace granum {

namespace settings_detail {

template <class T>
struct Reader;  // the spec type a field type reads, and how

template <>
struct Reader<Real> {
  static constexpr ParamType type = ParamType::real;
  static Real get(const ParamTable& p, const std::string& k) { return p.real(k); }
};
template <>
struct Reader<long long> {
  static constexpr ParamType type = ParamType::integer;
  static long long get(const ParamTable& p, const std::string& k) { return p.integer(k); }
};
template <>
struct Reader<int> {
  static constexpr ParamType type = ParamType::integer;
  // the schema's range keeps the value inside int when the spec says so; the plugin chose int for it
  static int get(const ParamTable& p, const std::string& k) { return static_cast<int>(p.integer(k)); }
};
template <>
struct Reader<bool> {
  static constexpr ParamType type = ParamType::boolean;
  static bool get(const ParamTable& p, const std::string& k) { return p.boolean(k); }
};
template <>
struct Reader<std::string> {
  static constexpr ParamType type = ParamType::string;
  static std::string get(const ParamTable& p, const std::string& k) { return p.string(k); }
};
template <>
struct Reader<Vec3> {
  static constexpr ParamType type = ParamType::vec3;
  static Vec3 get(const ParamTable& p, const std::string& k) { return p.vec3(k); }
};
template <>
struct Reader<std::vector<Real>> {
  static constexpr ParamType type = ParamType::real_list;
  static std::vector<Real> get(const ParamTable& p, const std::string& k) { return p.real_list(k); }
};
template <>
struct Reader<std::vector<std::string>> {
  static constexpr ParamType type = ParamType::string_list;
  static std::vector<std::string> get(const ParamTable& p, const std::string& k) { return p.string_list(k); }
};

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {
  using value_type = T;
};

}  // namespace settings_detail

template <class Settings>
class SettingsSchema {
 public:
  // Binds `member` to `spec`. Returns the schema, so that fields chain.
  template <class T>
  SettingsSchema& field(T Settings::*member, ParamSpec spec) & {
    add(member, std::move(spec));
    return *this;
  }
  template <class T>
  SettingsSchema&& field(T Settings::*member, ParamSpec spec) && {
    add(member, std::move(spec));
    return std::move(*this);
  }

  // The schema to register the plugin with (what validates scenarios and documents the plugin).
  const ParamSchema& specs() const { return specs_; }

  // Every bound field from its key of a table validated against specs(); the others keep their initialisers.
  Settings read(const ParamTable& p) const {
    Settings s{};
    for (const auto& r : readers_) r(s, p);
    return s;
  }

 private:
  template <class T>
  void add(T Settings::*member, ParamSpec spec) {
    using namespace settings_detail;
    if constexpr (IsOptional<T>::value) {
      using V = typename IsOptional<T>::value_type;
      check(spec, Reader<V>::type, !spec.required() && !spec.optional_ ? "has a default: bind it to a plain field"
                                                                      : nullptr,
            spec.optional_ ? nullptr : "is not optional (.opt()): bind it to a plain field");
      readers_.push_back([member, key = spec.name](Settings& s, const ParamTable& p) {
        if (p.has(key)) s.*member = Reader<V>::get(p, key);
      });
    } else {
      check(spec, Reader<T>::type, nullptr,
            spec.optional_ ? "is optional (.opt()) without a default: bind it to a std::optional field" : nullptr);
      readers_.push_back([member, key = spec.name](Settings& s, const ParamTable& p) {
        s.*member = Reader<T>::get(p, key);
      });
    }
    specs_.push_back(std::move(spec));
  }

  void check(const ParamSpec& spec, ParamType field_type, const char* problem1, const char* problem2) const {
    auto fail = [&](const std::string& why) {
      throw std::logic_error("settings schema: parameter '" + spec.name + "' " + why);
    };
    if (spec.type != field_type)
      fail(std::string("is declared ") + to_string(spec.type) + " but bound to a field that reads " +
           to_string(field_type));
    if (problem1) fail(problem1);
    if (problem2) fail(problem2);
    for (const ParamSpec& s : specs_)
      if (s.name == spec.name) fail("is bound twice");
  }

  ParamSchema specs_;
  std::vector<std::function<void(Settings&, const ParamTable&)>> readers_;
};

}  // namespace granum
