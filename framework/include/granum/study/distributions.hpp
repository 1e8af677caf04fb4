#pragma once
// F, t and chi-squared distribution helpers (Boost.Math), compiled once here: Boost.Math's incomplete gamma and beta
// functions are among the costliest templates of the build to instantiate, so no other file includes them.
// The F and t helpers: NaN in, NaN out, so callers need no special cases for df = 0.
namespace granum::study {

// Upper tail probability P(F > f) of the F(df1, df2) distribution.
double f_pvalue(double f, double df1, double df2);
// Critical value F such that P(F(df1, df2) > F) = alpha.
double f_critical(double alpha, double df1, double df2);
// Two-sided p value of a t statistic with df degrees of freedom.
double t_pvalue_two_sided(double t, double df);
// Critical value t such that P(|T| > t) = alpha.
double t_critical_two_sided(double alpha, double df);

// Chi-squared(df) distribution: P(X <= x), P(X > x) and the quantile x with P(X <= x) = p (Boost's own domain
// errors for df <= 0, x < 0 or p outside [0, 1]).
double chi2_cdf(double x, double df);
double chi2_upper_tail(double x, double df);
double chi2_quantile(double p, double df);
// The digamma function psi(x) = d ln Gamma(x) / dx.
double digamma(double x);

}  // namespace granum::study
