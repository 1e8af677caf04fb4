#pragma once
// Errors with a source location, collected rather than thrown one at a time, so that a scenario with five mistakes
// reports all five (GCC style: `file:line:column: error: key.path: message`).
#include <stdexcept>
#include <string>
#include <vector>

#include "granum/export.hpp"

namespace granum {

struct SourceLocation {
  std::string file;  // path as given, or "cli:--set" for command-line overrides
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
  std::string str() const;
};

struct Diagnostic {
  SourceLocation where;
  std::string key_path;  // dotted key path, e.g. walls[0].inner_diameter; may be empty
  std::string message;
  std::vector<std::string> notes;  // extra lines printed as `note: …`
  std::string str() const;
};

class GRANUM_API Diagnostics {
 public:
  void error(SourceLocation where, std::string key_path, std::string message, std::vector<std::string> notes = {});
  void append(const Diagnostics& other);
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  std::string str() const;  // all diagnostics, one per line (notes indented)
  // Throws ConfigError holding every diagnostic, if there is any.
  void throw_if_any() const;

 private:
  std::vector<Diagnostic> items_;
};

// Bad input (scenario, override, data file): the CLI exits with code 2.
class GRANUM_API ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(Diagnostics d);
  ConfigError(SourceLocation where, std::string key_path, std::string message);
  ~ConfigError() override;  // key function: typeinfo lives in libgranum, so plugins can throw it safely
  const Diagnostics& diagnostics() const { return diags_; }

 private:
  Diagnostics diags_;
};

// A plugin library that cannot be loaded or registered: exit code 2.
class GRANUM_API PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~PluginError() override;
};

// A failure while simulating (instability, tolerance exceeded): exit code 3.
class GRANUM_API SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~SimulationError() override;
};

// Edit distance, for "did you mean …" suggestions.
GRANUM_API std::size_t edit_distance(const std::string& a, const std::string& b);
// The candidate closest to `word` if it is close enough to be a plausible typo, else "".
GRANUM_API std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace granum
