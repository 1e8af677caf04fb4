// Marching squares for the target iso-line of a 2-factor response surface. Every crossing is bisected on its
// grid edge, so each vertex of the returned line satisfies f = target to ~1e-12, and the end points on the box
// boundary are exact: the "range of each factor along the line" is then accurate to the grid's curvature error.
#include "granum/study/iso_line.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace granum::study {

double IsoLine::length() const {
  double l = 0;
  for (const auto& pl : polylines)
    for (std::size_t i = 1; i < pl.size(); ++i) l += (pl[i] - pl[i - 1]).norm();
  return l;
}

namespace {

Eigen::Vector2d bisect(const Function2& f, double target, Eigen::Vector2d a, Eigen::Vector2d b) {
  double fa = f(a) - target;
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector2d m = 0.5 * (a + b);
    const double fm = f(m) - target;
    if ((fm >= 0) == (fa >= 0)) { a = m; fa = fm; } else { b = m; }
  }
  return 0.5 * (a + b);
}

// Newton steps along the gradient back onto f = target (used after resampling by arc length).
Eigen::Vector2d project(const Function2& f, double target, Eigen::Vector2d x, const Box& box) {
  const Eigen::Vector2d size = (box.upper - box.lower).head<2>();
  for (int it = 0; it < 4; ++it) {
    const double r = f(x) - target;
    Eigen::Vector2d g;
    for (int j = 0; j < 2; ++j) {
      const double h = 1e-7 * size(j);
      Eigen::Vector2d xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      g(j) = (f(xp) - f(xm)) / (2 * h);
    }
    if (g.squaredNorm() == 0) break;
    Eigen::Vector2d y = x - r * g / g.squaredNorm();
    y = y.cwiseMax(box.lower.head<2>()).cwiseMin(box.upper.head<2>());
    if (std::abs(f(y) - target) > std::abs(r)) break;
    x = y;
  }
  return x;
}

}  // namespace

IsoLine trace_iso_line(const Function2& f, const Box& box, double target, const IsoLineOptions& o) {
  IsoLine line;
  line.target = target;
  const int n = std::max(3, o.grid);
  const Eigen::Vector2d lo = box.lower.head<2>(), hi = box.upper.head<2>();
  auto node = [&](int i, int j) {
    return Eigen::Vector2d(lo(0) + (hi(0) - lo(0)) * i / (n - 1), lo(1) + (hi(1) - lo(1)) * j / (n - 1));
  };
  std::vector<double> g(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g[j * n + i] = f(node(i, j)) - target;
  auto pos = [&](int i, int j) { return g[j * n + i] >= 0; };

  // Edge ids: horizontal edge from (i,j) to (i+1,j) = 2 (j n + i); vertical edge (i,j)-(i,j+1) = 2 (j n + i) + 1.
  std::unordered_map<long, Eigen::Vector2d> crossing;
  auto edge_point = [&](long id) -> const Eigen::Vector2d& {
    auto it = crossing.find(id);
    if (it != crossing.end()) return it->second;
    const long base = id / 2;
    const int i = static_cast<int>(base % n), j = static_cast<int>(base / n);
    const Eigen::Vector2d a = node(i, j), b = id % 2 == 0 ? node(i + 1, j) : node(i, j + 1);
    return crossing.emplace(id, bisect(f, target, a, b)).first->second;
  };
  std::vector<std::pair<long, long>> segments;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const bool s0 = pos(i, j), s1 = pos(i + 1, j), s2 = pos(i + 1, j + 1), s3 = pos(i, j + 1);
      const long e0 = 2L * (j * n + i), e1 = 2L * (j * n + i + 1) + 1, e2 = 2L * ((j + 1) * n + i),
                 e3 = 2L * (j * n + i) + 1;
      std::vector<long> cut;
      if (s0 != s1) cut.push_back(e0);
      if (s1 != s2) cut.push_back(e1);
      if (s2 != s3) cut.push_back(e2);
      if (s3 != s0) cut.push_back(e3);
      if (cut.size() == 2) {
        segments.emplace_back(cut[0], cut[1]);
      } else if (cut.size() == 4) {
        // Saddle: the centre value decides which diagonal pair of corners is connected.
        const bool sc = f(0.5 * (node(i, j) + node(i + 1, j + 1))) - target >= 0;
        if (sc == s0) {
          segments.emplace_back(e0, e1);
          segments.emplace_back(e2, e3);
        } else {
          segments.emplace_back(e3, e0);
          segments.emplace_back(e1, e2);
        }
      }
    }
  // Chain segments into polylines: open chains (ending on the box boundary) first, then closed loops.
  std::unordered_map<long, std::vector<std::size_t>> at;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    at[segments[s].first].push_back(s);
    at[segments[s].second].push_back(s);
  }
  std::vector<bool> used(segments.size(), false);
  auto walk = [&](long start) {
    std::vector<Eigen::Vector2d> pl{edge_point(start)};
    long cur = start;
    for (;;) {
      std::size_t next = segments.size();
      for (std::size_t s : at[cur])
        if (!used[s]) { next = s; break; }
      if (next == segments.size()) break;
      used[next] = true;
      cur = segments[next].first == cur ? segments[next].second : segments[next].first;
      pl.push_back(edge_point(cur));
    }
    return pl;
  };
  std::vector<long> ends;
  for (const auto& [id, segs] : at)
    if (segs.size() == 1) ends.push_back(id);
  std::sort(ends.begin(), ends.end());  // deterministic order
  for (long id : ends)
    if (!used[at[id][0]]) line.polylines.push_back(walk(id));
  for (std::size_t s = 0; s < segments.size(); ++s)
    if (!used[s]) line.polylines.push_back(walk(segments[s].first));

  if (line.polylines.empty()) return line;
  line.range_min = Eigen::Vector2d::Constant(INFINITY);
  line.range_max = Eigen::Vector2d::Constant(-INFINITY);
  for (const auto& pl : line.polylines)
    for (const auto& p : pl) {
      line.range_min = line.range_min.cwiseMin(p);
      line.range_max = line.range_max.cwiseMax(p);
    }
  // Resample so that the returned points cover the whole set evenly.
  const double spacing = o.spacing > 0 ? o.spacing : (hi - lo).norm() / 60.0;
  for (const auto& pl : line.polylines) {
    line.points.push_back(pl.front());
    double since = 0;
    for (std::size_t i = 1; i < pl.size(); ++i) {
      const double seg = (pl[i] - pl[i - 1]).norm();
      double t = spacing - since;
      while (t < seg) {
        line.points.push_back(project(f, target, pl[i - 1] + (pl[i] - pl[i - 1]) * (t / seg), box));
        t += spacing;
      }
      since = seg - (t - spacing);
    }
    if ((pl.back() - line.points.back()).norm() > 1e-3 * spacing) line.points.push_back(pl.back());
  }
  return line;
}

bool nearest_on_iso_line(const IsoLine& line, const Eigen::Vector2d& p, Eigen::Vector2d& nearest, double& distance) {
  distance = INFINITY;
  for (const auto& pl : line.polylines)
    for (std::size_t i = 0; i < pl.size(); ++i) {
      Eigen::Vector2d q = pl[i];
      if (i + 1 < pl.size()) {
        const Eigen::Vector2d d = pl[i + 1] - pl[i];
        const double t = d.squaredNorm() > 0 ? std::clamp((p - pl[i]).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        q = pl[i] + t * d;
      }
      const double dist = (q - p).norm();
      if (dist < distance) { distance = dist; nearest = q; }
    }
  return std::isfinite(distance);
}

std::vector<Eigen::VectorXd> iso_surface_points(const std::function<double(const Eigen::VectorXd&)>& f,
                                                const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad,
                                                const Box& box, double target, int starts) {
  std::vector<Eigen::VectorXd> out;
  const double scale = std::max(1.0, std::abs(target));
  for (auto x : start_points(box, starts)) {
    bool ok = false;
    for (int it = 0; it < 50; ++it) {
      const double r = f(x) - target;
      if (std::abs(r) < 1e-10 * scale) { ok = true; break; }
      const Eigen::VectorXd g = grad(x);
      if (g.squaredNorm() == 0) break;
      x = box.clamp(x - r * g / g.squaredNorm());
    }
    if (ok && box.contains(x)) out.push_back(x);
  }
  return out;
}

}  // namespace granum::study
