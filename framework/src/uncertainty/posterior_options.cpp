// The parts of a posterior request shared by the single-condition and the joint workflow: parameter ranges and
// priors, sampler settings.
#include <stdexcept>

#include <fmt/format.h>

#include "granum/uncertainty/posterior_workflow.hpp"

namespace granum::uncertainty {

void apply_ranges_and_priors(CalibrationProblem& pb, const std::vector<ParameterRange>& ranges,
                             const std::vector<ParameterPrior>& priors) {
  auto param = [&](const std::string& name, const std::string& option) -> Parameter& {
    const int i = pb.index_of(name);
    if (i < 0) throw std::invalid_argument(fmt::format("{}: '{}' is not a calibrated parameter", option, name));
    return pb.parameters[static_cast<std::size_t>(i)];
  };
  for (const auto& r : ranges) {
    Parameter& p = param(r.name, "--range");
    p.lower = r.lower;
    p.upper = r.upper;
    if (!(p.upper > p.lower)) throw std::invalid_argument(fmt::format("--range: empty range for {}", r.name));
  }
  for (const auto& pr : priors) {
    Parameter& p = param(pr.name, "--prior");
    p.prior = pr.kind;
    if (pr.kind == PriorKind::Uniform) continue;
    p.mean = pr.mean;
    p.sd = pr.sd;
    if (!(p.sd > 0)) throw std::invalid_argument("--prior: the sd must be > 0");
  }
}

PosteriorOptions posterior_options(const ChainRequest& chain, int default_iterations, const CalibrationProblem& pb,
                                   const std::optional<std::pair<std::string, std::string>>& axes) {
  PosteriorOptions o;
  o.mcmc.iterations = default_iterations;
  if (chain.chains) o.mcmc.chains = *chain.chains;
  if (chain.iterations) o.mcmc.iterations = *chain.iterations;
  if (chain.thin) o.mcmc.thin = *chain.thin;
  if (o.mcmc.thin < 1) throw std::invalid_argument("--thin: at least 1");
  if (chain.seed) o.mcmc.seed = *chain.seed;
  if (o.mcmc.chains < 2) throw std::invalid_argument("--chains: at least 2 (R-hat compares chains)");
  if (o.mcmc.iterations < 200) throw std::invalid_argument("--iterations: at least 200");
  if (axes) {
    o.fx = pb.index_of(axes->first);
    o.fy = pb.index_of(axes->second);
    if (o.fx < 0 || o.fy < 0 || o.fx == o.fy)
      throw std::invalid_argument(fmt::format("--axes: '{},{}' must name two different parameters", axes->first, axes->second));
  }
  return o;
}

}  // namespace granum::uncertainty
