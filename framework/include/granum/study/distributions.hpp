#pragma once
// F and t distribution helpers (Boost.Math). NaN in, NaN out, so callers need no special cases for df = 0.
namespace granum::study {

// Upper tail probability P(F > f) of the F(df1, df2) distribution.
double f_pvalue(double f, double df1, double df2);
// Critical value F such that P(F(df1, df2) > F) = alpha.
double f_critical(double alpha, double df1, double df2);
// Two-sided p value of a t statistic with df degrees of freedom.
double t_pvalue_two_sided(double t, double df);
// Critical value t such that P(|T| > t) = alpha.
double t_critical_two_sided(double alpha, double df);

}  // namespace granum::study
