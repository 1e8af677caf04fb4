#pragma once
// Terminal reports (plain text tables) of fits and ANOVAs, in Design-Expert's layout.
#include <string>

#include "granum/study/oneway_anova.hpp"
#include "granum/study/response_surface.hpp"

namespace granum::study {

std::string format_anova_table(const ResponseSurfaceFit& fit);
std::string format_fit_statistics(const ResponseSurfaceFit& fit);
std::string format_coefficients(const ResponseSurfaceFit& fit);
// "AOR = +47.55 +10.20 A ..." in coded and in actual factors.
std::string format_equations(const ResponseSurfaceFit& fit);
std::string format_diagnostics(const ResponseSurfaceFit& fit);
std::string format_fit_report(const ResponseSurfaceFit& fit);
std::string format_oneway_report(const OneWayAnova& a, const std::string& title);
// p value as Design-Expert prints it: "< 0.0001" or 4 decimals; "" for NaN.
std::string format_p(double p);

}  // namespace granum::study
