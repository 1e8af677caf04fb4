// `granum study joint SPEC.toml [--json OUT.json] ...`: read into a uncertainty::JointRequest.
#include <iostream>

#include "study_commands.hpp"

namespace granum::cli {

int study_joint(const std::vector<std::string>& args) {
  OptionSpec spec;
  spec.valued = {"json", "svg", "samples", "seed", "iterations", "thin", "chains"};
  const Arguments a = Arguments::parse(args, spec, "joint");
  uncertainty::JointRequest rq;
  rq.spec = study_input(a);
  rq.chain = chain_request(a);
  rq.json = a.value("json");
  rq.svg = a.value("svg");
  rq.samples = a.value("samples");
  uncertainty::run_joint(rq, std::cout);
  return kOk;
}

}  // namespace granum::cli
