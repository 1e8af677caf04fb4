#pragma once
// Option parsing shared by `study posterior` and `study joint`: "--key value" / "--key=value", some keys
// repeatable; errors are std::invalid_argument with the option named (exit status 2 through run_study_cli).
#include <map>
#include <string>
#include <vector>

#include "granum/study/posterior.hpp"

namespace granum::study {

struct CliArgs {
  std::string command, input;
  std::map<std::string, std::vector<std::string>> opt;
  bool has(const std::string& k) const { return opt.count(k) > 0; }
  std::string value(const std::string& k) const { return has(k) ? opt.at(k).front() : std::string(); }
  std::string need(const std::string& k) const;  // throws when absent or empty
  std::vector<std::string> list(const std::string& k) const { return has(k) ? opt.at(k) : std::vector<std::string>{}; }
};

CliArgs parse_cli_args(const std::vector<std::string>& args, const std::vector<std::string>& single,
                       const std::vector<std::string>& repeatable);
double cli_number(const std::string& s, const std::string& what);
void write_cli_file(const std::string& path, const std::string& text);
// --range A=LO:HI,... and --prior A=normal:MEAN:SD|uniform,... applied to the problem's parameters.
void apply_ranges_and_priors(CalibrationProblem& pb, const std::string& range, const std::string& prior);
// --chains, --iterations, --seed, --axes X,Y.
PosteriorOptions posterior_options(const CliArgs& a, const CalibrationProblem& pb);

}  // namespace granum::study
