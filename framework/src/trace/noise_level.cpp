// The pure error against a declared noise level. An effect that changes from one replicate of a condition to the
// next (a drift in run order when the runs are randomised, a covariate measured per run) adds to the spread within
// conditions: the pure error grows with it and the lack-of-fit test, which compares the two, sees nothing. A noise
// sd known from elsewhere (repeatability runs, the instrument) does not grow: SS_PE / sigma^2 is chi2 on df_PE.
#include <cmath>

#include <fmt/format.h>

#include "granum/study/distributions.hpp"
#include "trace/robust_internal.hpp"

namespace granum::trace::detail {

NoiseCheck check_noise_level(const LackOfFit& pure_error, double declared_sd, double alpha, const std::string& what) {
  NoiseCheck c;
  c.declared_sd = declared_sd;
  if (!std::isfinite(declared_sd) || !(declared_sd > 0)) return c;
  c.df = pure_error.df_pure_error;
  if (!(c.df > 0)) {
    c.message = "no replicated conditions: the pure error cannot be compared with the declared noise";
    return c;
  }
  c.checked = true;
  c.sd = std::sqrt(pure_error.ss_pure_error / c.df);
  c.chi2 = pure_error.ss_pure_error / (declared_sd * declared_sd);
  c.p_value = study::chi2_upper_tail(c.chi2, c.df);
  c.p_below = study::chi2_cdf(c.chi2, c.df);
  c.exceeds = c.p_value < alpha;
  c.below = c.p_below < alpha;
  c.message = fmt::format("{} sd {:.4g} vs declared noise sd {:.4g}: chi2 = {:.4g} on {:g} df, p = {:.3g}", what, c.sd,
                          declared_sd, c.chi2, c.df, c.p_value);
  if (c.exceeds)
    c.message += ": the replicates of a condition differ by more than the noise (something changes from run to run: "
                 "run order, a condition of the run)";
  else if (c.below)
    c.message += fmt::format(" (below: p = {:.3g}): the replicates agree better than the declared noise (sub-samples "
                             "of one run, or the declared sd too large)", c.p_below);
  return c;
}

}  // namespace granum::trace::detail
