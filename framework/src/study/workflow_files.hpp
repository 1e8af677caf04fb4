#pragma once
// Pieces the study workflows (fit, anova, optimize, posterior, joint) share: writing an output file, reading a
// numeric table cell.
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "granum/core/atomic_file.hpp"
#include "granum/io/csv_table.hpp"

namespace granum::study::detail {

// Finite numeric cell, else a file:line:column error at that cell.
inline double finite_cell(const io::CsvTable& t, std::size_t r, std::size_t c) {
  const double v = t.number(r, c);
  if (!std::isfinite(v)) throw t.error_at(r, c, fmt::format("non-finite value in column '{}'", t.header()[c]));
  return v;
}

}  // namespace granum::study::detail
