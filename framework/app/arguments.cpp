#include "arguments.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "granum/io/csv_table.hpp"

namespace granum::cli {

namespace {

bool listed(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

// "-" alone and negative numbers are values, not options.
bool looks_like_option(const std::string& s) { return s.size() > 1 && s[0] == '-' && !try_number(s); }

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

}  // namespace

Arguments Arguments::parse(const std::vector<std::string>& items, const OptionSpec& spec, const std::string& command) {
  Arguments a;
  a.command_ = command;
  a.items_ = items;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string& s = items[i];
    if (!looks_like_option(s)) {
      if (a.positionals_.size() >= spec.max_positionals) throw ArgumentError(fmt::format("unexpected argument '{}'", s));
      a.positionals_.push_back(s);
      continue;
    }
    std::string key, value;
    bool inline_value = false;
    if (s.rfind("--", 0) == 0) {
      key = s.substr(2);
      if (const auto eq = key.find('='); eq != std::string::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
        inline_value = true;
      }
    } else if (const auto it = spec.short_names.find(s); it != spec.short_names.end()) {
      key = it->second;
    } else {
      throw ArgumentError(fmt::format("unknown option '{}' for '{}'", s, command));
    }
    if (listed(spec.flags, key)) {
      if (inline_value) throw ArgumentError(fmt::format("option '--{}' takes no value", key));
      if (!listed(a.flags_, key)) a.flags_.push_back(key);
      continue;
    }
    const bool repeatable = listed(spec.repeatable, key);
    if (!repeatable && !listed(spec.valued, key))
      throw ArgumentError(fmt::format("unknown option '--{}' for '{}'", key, command));
    if (!inline_value) {
      if (i + 1 >= items.size()) throw ArgumentError(fmt::format("option '--{}' needs a value", key));
      value = items[++i];
    }
    if (!repeatable && a.values_.count(key)) throw ArgumentError(fmt::format("option '--{}' given twice", key));
    a.values_[key].push_back(value);
  }
  return a;
}

bool Arguments::has(const std::string& key) const { return values_.count(key) > 0 || listed(flags_, key); }

std::string Arguments::value(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? std::string() : it->second.front();
}

std::string Arguments::value_or(const std::string& key, const std::string& fallback) const {
  return values_.count(key) ? value(key) : fallback;
}

std::string Arguments::need(const std::string& key) const {
  const std::string v = value(key);
  if (v.empty()) throw ArgumentError(fmt::format("'{}' needs --{}", command_, key));
  return v;
}

const std::vector<std::string>& Arguments::values(const std::string& key) const {
  static const std::vector<std::string> none;
  const auto it = values_.find(key);
  return it == values_.end() ? none : it->second;
}

std::optional<double> Arguments::number(const std::string& key) const {
  if (!values_.count(key)) return std::nullopt;
  return parse_number(value(key), "--" + key);
}

std::optional<long long> Arguments::integer(const std::string& key) const {
  if (!values_.count(key)) return std::nullopt;
  return parse_integer(value(key), "--" + key);
}

std::optional<double> try_number(const std::string& text) {
  double v = 0;
  if (!io::parse_double(text, v) || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long long> try_integer(const std::string& text) {
  const std::string t = trimmed(text);
  long long v = 0;
  const char* end = t.data() + t.size();
  const auto [p, ec] = std::from_chars(t.data() + (!t.empty() && t[0] == '+'), end, v);
  if (t.empty() || ec != std::errc() || p != end) return std::nullopt;
  return v;
}

double parse_number(const std::string& text, const std::string& what) {
  const auto v = try_number(text);
  if (!v) throw ArgumentError(fmt::format("{}: '{}' is not a number", what, text));
  return *v;
}

long long parse_integer(const std::string& text, const std::string& what) {
  const auto v = try_integer(text);
  if (!v) throw ArgumentError(fmt::format("{}: '{}' is not a whole number", what, text));
  return *v;
}

std::vector<std::string> split_list(const std::string& s, char sep, bool drop_empty) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    std::string item = trimmed(cur);
    cur.clear();
    if (!item.empty() || !drop_empty) out.push_back(item);
  };
  for (char c : s) {
    if (c == sep) flush();
    else cur += c;
  }
  flush();
  return out;
}

std::map<std::string, std::string> key_values(const std::string& s, const std::string& option) {
  std::map<std::string, std::string> m;
  for (const auto& item : split_list(s, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw ArgumentError(fmt::format("--{}: '{}' is not NAME=VALUE", option, item));
    m[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return m;
}

}  // namespace granum::cli
