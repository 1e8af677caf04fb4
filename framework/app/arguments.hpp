#pragma once
// The one argv parser of the `granum` executable. Every subcommand declares its options (valued, repeatable,
// flags, short names) and how many positionals it takes; parse() reads `--key value`, `--key=value`, flags and
// positionals, and refuses unknown options, missing values and a single-valued option given twice.
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace granum::cli {

// Bad command-line input (exit status 2); the message names the option.
struct ArgumentError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct OptionSpec {
  std::vector<std::string> valued;      // --key VALUE or --key=VALUE, at most once
  std::vector<std::string> repeatable;  // --key VALUE, any number of times, in order
  std::vector<std::string> flags;       // --key
  std::map<std::string, std::string> short_names;  // "-o" -> "output"
  std::size_t max_positionals = 1;
};

class Arguments {
 public:
  // `command` names the subcommand in the messages ("unknown option '--x' for 'fit'").
  static Arguments parse(const std::vector<std::string>& items, const OptionSpec& spec, const std::string& command);

  const std::string& command() const { return command_; }
  bool has(const std::string& key) const;  // a value given, or a flag set
  std::string value(const std::string& key) const;  // "" when not given
  std::string value_or(const std::string& key, const std::string& fallback) const;
  std::string need(const std::string& key) const;   // throws unless given and non-empty
  const std::vector<std::string>& values(const std::string& key) const;  // a repeatable key's values
  const std::vector<std::string>& positionals() const { return positionals_; }
  std::optional<double> number(const std::string& key) const;   // strict, finite
  std::optional<long long> integer(const std::string& key) const;  // strict whole number
  // The options as given, in order, as "--key value": what a run records as its command line.
  const std::vector<std::string>& items() const { return items_; }

 private:
  std::string command_;
  std::vector<std::string> items_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> flags_;
  std::vector<std::string> positionals_;
};

// "TEXT" as a finite number, else ArgumentError "WHAT: 'TEXT' is not a number".
double parse_number(const std::string& text, const std::string& what);
// "TEXT" as a whole number, else ArgumentError "WHAT: 'TEXT' is not a whole number".
long long parse_integer(const std::string& text, const std::string& what);
// The same without throwing.
std::optional<double> try_number(const std::string& text);
std::optional<long long> try_integer(const std::string& text);

// "a, b,c" -> {"a", "b", "c"}: split at `sep`, blanks trimmed; empty items kept unless `drop_empty`.
std::vector<std::string> split_list(const std::string& s, char sep = ',', bool drop_empty = false);
// "A=0.15,B=0.45" -> {A: "0.15", B: "0.45"}; ArgumentError "--OPTION: 'ITEM' is not NAME=VALUE".
std::map<std::string, std::string> key_values(const std::string& s, const std::string& option);

}  // namespace granum::cli
