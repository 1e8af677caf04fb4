#include "granum/diagnostics.hpp"

#include <algorithm>
#include <sstream>

namespace granum {

std::string SourceLocation::str() const {
  std::ostringstream o;
  o << (file.empty() ? "<input>" : file);
  if (line > 0) {
    o << ':' << line;
    if (column > 0) o << ':' << column;
  }
  return o.str();
}

std::string Diagnostic::str() const {
  std::ostringstream o;
  o << where.str() << ": error: ";
  if (!key_path.empty()) o << key_path << ": ";
  o << message;
  for (const auto& n : notes) o << "\n  note: " << n;
  return o.str();
}

void Diagnostics::error(SourceLocation where, std::string key_path, std::string message,
                        std::vector<std::string> notes) {
  items_.push_back({std::move(where), std::move(key_path), std::move(message), std::move(notes)});
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

std::string Diagnostics::str() const {
  std::string s;
  for (const auto& d : items_) {
    s += d.str();
    s += '\n';
  }
  return s;
}

void Diagnostics::throw_if_any() const {
  if (!items_.empty()) throw ConfigError(*this);
}

ConfigError::ConfigError(Diagnostics d) : std::runtime_error(d.str()), diags_(std::move(d)) {}

ConfigError::ConfigError(SourceLocation where, std::string key_path, std::string message)
    : ConfigError([&] {
        Diagnostics d;
        d.error(std::move(where), std::move(key_path), std::move(message));
        return d;
      }()) {}

ConfigError::~ConfigError() = default;
PluginError::~PluginError() = default;
SimulationError::~SimulationError() = default;

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // A plausible typo: at most a third of the word's letters wrong (and at least two allowed: "plain" -> "plane").
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

}  // namespace granum
