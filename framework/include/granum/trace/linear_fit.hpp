#pragma once
// The trace's least squares is the study module's matrix solver (granum/study/linear_fit.hpp): the same code fits
// the surrogate trace's variants, the mixed model of sub-samples within runs and the simulation-backed trace's
// bounded linearised model (sim_linear.cpp: an active set over this solver).
#include "granum/study/linear_fit.hpp"

namespace granum::trace {

using study::LinearFit;
using study::fit_linear;
using study::fit_linear_rows;
using study::leverages;
using study::group_indicators;

}  // namespace granum::trace
