#include "granum/study/distributions.hpp"

#include <cmath>
#include <limits>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/digamma.hpp>

#include "granum/core/types.hpp"

namespace granum::study {

namespace {
bool ok(double df) { return std::isfinite(df) && df > 0; }
}  // namespace

double f_pvalue(double f, double df1, double df2) {
  if (!ok(df1) || !ok(df2) || std::isnan(f)) return kNaN;
  if (f <= 0) return 1.0;
  if (std::isinf(f)) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(df1, df2), f));
}

double f_critical(double alpha, double df1, double df2) {
  if (!ok(df1) || !ok(df2) || !(alpha > 0 && alpha < 1)) return kNaN;
  return boost::math::quantile(boost::math::complement(boost::math::fisher_f_distribution<double>(df1, df2), alpha));
}

double t_pvalue_two_sided(double t, double df) {
  if (!ok(df) || std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::students_t_distribution<double>(df), std::abs(t)));
}

double t_critical_two_sided(double alpha, double df) {
  if (!ok(df) || !(alpha > 0 && alpha < 1)) return kNaN;
  return boost::math::quantile(boost::math::complement(boost::math::students_t_distribution<double>(df), alpha / 2));
}

double chi2_cdf(double x, double df) { return boost::math::cdf(boost::math::chi_squared_distribution<double>(df), x); }

double chi2_upper_tail(double x, double df) {
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(df), x));
}

double chi2_quantile(double p, double df) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(df), p);
}

double digamma(double x) { return boost::math::digamma(x); }

}  // namespace granum::study
