// Reads a LIGGGHTS/LAMMPS text dump of spheres (`dump D all custom N FILE id x y z vx vy vz omegax omegay omegaz`)
// into a bench Snapshot, so drum_spheres can time its steps from the very bed LIGGGHTS times its own from
// (benchmarks/liggghts_side_by_side.sh). Columns are found by name on the "ITEM: ATOMS" line; rows are sorted by id
// so the bodies are added in the same order whatever the ranks that wrote the dump. A bad file stops with its line.
#pragma once

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"

namespace granum::bench {

inline Snapshot read_liggghts_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::vector<std::string> need = {"id", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"};
  std::map<std::string, std::size_t> col;
  std::string line;
  long lineno = 0;
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(lineno) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
    std::istringstream h(line.substr(11));
    std::string name;
    for (std::size_t k = 0; h >> name; ++k) col[name] = k;
    for (const auto& c : need)
      if (!col.count(c))
        fail("expected a column '" + c + "' on the ITEM: ATOMS line (dump ... custom id x y z vx vy vz omegax " +
             "omegay omegaz, as benchmarks/liggghts/in.drum_dump)");
    break;
  }
  if (col.empty()) throw std::runtime_error(path + ": no 'ITEM: ATOMS' line: not a LIGGGHTS custom dump");
  std::size_t at[10];  // the column of each of `need`, in its order
  for (std::size_t k = 0; k < need.size(); ++k) at[k] = col[need[k]];
  std::vector<std::pair<long, std::vector<double>>> rows;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.rfind("ITEM:", 0) == 0) break;  // a second snapshot: only the first is read
    std::istringstream r(line);
    std::vector<double> v;
    for (double x; r >> x;) v.push_back(x);
    if (v.empty()) continue;
    if (v.size() < col.size())
      fail("expected " + std::to_string(col.size()) + " numbers, found " + std::to_string(v.size()));
    rows.emplace_back(static_cast<long>(v[at[0]]), std::move(v));
  }
  if (rows.empty()) throw std::runtime_error(path + ": no atoms after the ITEM: ATOMS line");
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Snapshot s;
  const auto vec = [&](const std::vector<double>& v, std::size_t first) {  // need[first .. first + 2]
    return Vec3(v[at[first]], v[at[first + 1]], v[at[first + 2]]);
  };
  for (const auto& [id, v] : rows) {
    s.x.push_back(vec(v, 1));
    s.v.push_back(vec(v, 4));
    s.w.push_back(vec(v, 7));
    s.q.push_back(Quat::Identity());
  }
  return s;
}

}  // namespace granum::bench
