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

// Atomically, creating its folder: a run stopped half way leaves no truncated output.
inline void write_output_file(const std::filesystem::path& p, const std::string& text) {
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  granum::write_file_atomically(p, text);
}

// Finite numeric cell, else a file:line:column error at that cell.
inline double finite_cell(const io::CsvTable& t, std::size_t r, std::size_t c) {
  const double v = t.number(r, c);
  if (!std::isfinite(v)) throw t.error_at(r, c, fmt::format("non-finite value in column '{}'", t.header()[c]));
  return v;
}

}  // namespace granum::study::detail
