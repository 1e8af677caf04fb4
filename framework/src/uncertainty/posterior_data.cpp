// Measured replicates from a CSV table, filtered by condition columns.
#include "granum/uncertainty/posterior_data.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/io/csv_table.hpp"

namespace granum::uncertainty {

namespace {
std::string trim(std::string s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.erase(0, 1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.pop_back();
  return s;
}
bool same_value(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  if (io::parse_double(trim(a), x) && io::parse_double(trim(b), y)) return x == y;
  return trim(a) == trim(b);
}
}  // namespace

std::vector<std::pair<std::string, std::string>> parse_assignments(const std::string& text, const std::string& option) {
  std::vector<std::pair<std::string, std::string>> out;
  std::string cur;
  auto flush = [&] {
    const std::string item = trim(cur);
    cur.clear();
    if (item.empty()) return;
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument(fmt::format("{}: '{}' is not NAME=VALUE", option, item));
    out.emplace_back(trim(item.substr(0, eq)), trim(item.substr(eq + 1)));
  };
  for (char c : text) {
    if (c == ',') flush(); else cur += c;
  }
  flush();
  return out;
}

Observation observation_from_csv(const std::string& path, const std::string& response,
                                 const std::vector<std::pair<std::string, std::string>>& where) {
  const io::CsvTable t = io::CsvTable::read(path);
  const std::size_t rc = t.column_index(response);
  std::vector<std::size_t> wc;
  for (const auto& w : where) wc.push_back(t.column_index(w.first));
  std::vector<double> y;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    bool ok = true;
    for (std::size_t k = 0; k < where.size() && ok; ++k) ok = same_value(t.cell(r, wc[k]), where[k].second);
    if (!ok) continue;
    const double v = t.number(r, rc);
    if (!std::isfinite(v)) throw t.error_at(r, rc, fmt::format("non-finite value in column '{}'", response));
    y.push_back(v);
  }
  std::string cond;
  for (const auto& w : where) cond += fmt::format("{}{}={}", cond.empty() ? "" : ",", w.first, w.second);
  if (y.size() < 2)
    throw std::invalid_argument(fmt::format("{}:1:1: error: {} row(s) match {}: at least 2 replicates are needed", path,
                                            y.size(), cond.empty() ? "(all rows)" : cond));
  return observation_from_values(y);
}

}  // namespace granum::uncertainty
