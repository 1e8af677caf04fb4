// Triangle-mesh wall: STL reader, closest point on a triangle, uniform grid candidates, deduplicated contacts.
#include "granum/walls/stl_wall.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "granum/diagnostics.hpp"
#include "granum/geometry/stl.hpp"

namespace granum {

namespace {

[[noreturn]] void stl_fail(const std::filesystem::path& f, const std::string& msg) {
  throw ConfigError(SourceLocation{f.string(), 0, 0}, "file", msg);
}

}  // namespace

StlTriangles read_stl_file(const std::filesystem::path& file, Real scale) {
  StlReadOptions o;
  o.scale = scale;
  TriangleMesh m;
  try {
    m = read_stl(file, o);
  } catch (const StlError& e) {
    stl_fail(file, e.what());
  }
  if (m.triangles.empty()) stl_fail(file, "STL file has no triangles");
  return StlTriangles{std::move(m.vertices), std::move(m.triangles)};
}

// Ericson, Real-Time Collision Detection §5.1.5, with the Voronoi region reported as the feature.
Vec3 triangle_closest_point_feature(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& feature) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) { feature = 4; return a; }
  const Vec3 bp = p - b;
  const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) { feature = 5; return b; }
  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) { feature = 1; return a + (d1 / (d1 - d3)) * ab; }
  const Vec3 cp = p - c;
  const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) { feature = 6; return c; }
  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) { feature = 3; return a + (d2 / (d2 - d6)) * ac; }
  const Real va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    feature = 2;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  feature = 0;
  const Real denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

StlWall::StlWall(StlTriangles mesh, Index material, Motion motion, std::string part_name)
    : mesh_(std::move(mesh)), motion_(motion) {
  if (mesh_.triangles.empty()) throw ConfigError(SourceLocation{}, "file", "mesh wall without triangles");
  parts_ = {{std::move(part_name), material}};
  build_grid();
  // closed = every (undirected) edge belongs to exactly two triangles
  std::map<std::pair<Index, Index>, int> edges;
  for (const auto& t : mesh_.triangles)
    for (int k = 0; k < 3; ++k) {
      Index a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      if (a > b) std::swap(a, b);
      ++edges[{a, b}];
    }
  closed_ = std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
  if (closed_ && motion_.type == Motion::Type::rotation) {
    const Vec3 a = motion_.axis.normalized();
    Real smin = std::numeric_limits<Real>::infinity(), smax = -smin, rmax = 0;
    for (const auto& v : mesh_.vertices) {
      const Vec3 d = v - motion_.center;
      const Real s = d.dot(a);
      smin = std::min(smin, s);
      smax = std::max(smax, s);
      rmax = std::max(rmax, (d - s * a).norm());
    }
    drum_frame_.origin = motion_.center + smin * a;
    drum_frame_.axis = a;
    drum_frame_.radius = rmax;
    drum_frame_.length = smax - smin;
  }
  for (const auto& v : mesh_.vertices) {
    Real arm = 0;
    if (motion_.type == Motion::Type::rotation) {
      const Vec3 d = v - motion_.center;
      arm = (d - d.dot(motion_.axis) * motion_.axis).norm();
    }
    max_arm_ = std::max(max_arm_, arm);
  }
}

StlWall::~StlWall() = default;

void StlWall::build_grid() {
  lo_ = Vec3::Constant(std::numeric_limits<Real>::max());
  hi_ = -lo_;
  Real edge = 0;
  for (const auto& t : mesh_.triangles) {
    for (int k = 0; k < 3; ++k) {
      lo_ = lo_.cwiseMin(mesh_.vertices[t[k]]);
      hi_ = hi_.cwiseMax(mesh_.vertices[t[k]]);
    }
    edge += (mesh_.vertices[t[1]] - mesh_.vertices[t[0]]).norm();
  }
  edge /= static_cast<Real>(mesh_.triangles.size());
  const Vec3 ext = (hi_ - lo_).cwiseMax(Vec3::Constant(1e-9));
  // Cell about the mean edge, at most ~64^3 cells.
  cell_ = std::max(edge, ext.maxCoeff() / 64.0);
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil(ext[k] / cell_)) + 1);
  const std::size_t nc = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  std::vector<std::vector<Index>> cells(nc);
  for (std::size_t t = 0; t < mesh_.triangles.size(); ++t) {
    Vec3 a = mesh_.vertices[mesh_.triangles[t][0]], b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(mesh_.vertices[mesh_.triangles[t][k]]);
      b = b.cwiseMax(mesh_.vertices[mesh_.triangles[t][k]]);
    }
    int i0[3], i1[3];
    for (int k = 0; k < 3; ++k) {
      i0[k] = std::clamp(static_cast<int>((a[k] - lo_[k]) / cell_), 0, dims_[k] - 1);
      i1[k] = std::clamp(static_cast<int>((b[k] - lo_[k]) / cell_), 0, dims_[k] - 1);
    }
    for (int x = i0[0]; x <= i1[0]; ++x)
      for (int y = i0[1]; y <= i1[1]; ++y)
        for (int z = i0[2]; z <= i1[2]; ++z)
          cells[(static_cast<std::size_t>(x) * dims_[1] + y) * dims_[2] + z].push_back(static_cast<Index>(t));
  }
  cell_start_.assign(nc + 1, 0);
  for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] = cell_start_[c] + static_cast<Index>(cells[c].size());
  cell_items_.clear();
  cell_items_.reserve(static_cast<std::size_t>(cell_start_[nc]));
  for (auto& c : cells) cell_items_.insert(cell_items_.end(), c.begin(), c.end());
}

void StlWall::set_time(Real t) { time_ = t; }

void StlWall::find_candidates(const SphereArrays& sp, Real skin, std::vector<WallCandidate>& out) const {
  std::vector<Index> found;
  for (std::size_t i = 0; i < sp.size(); ++i) {
    const Vec3 x = motion_.inverse(sp.x[i], time_);
    const Real cut = sp.radius[i] + skin;
    int i0[3], i1[3];
    bool outside = false;
    for (int k = 0; k < 3; ++k) {
      const int a = static_cast<int>(std::floor((x[k] - cut - lo_[k]) / cell_));
      const int b = static_cast<int>(std::floor((x[k] + cut - lo_[k]) / cell_));
      if (b < 0 || a > dims_[k] - 1) outside = true;
      i0[k] = std::max(a, 0);
      i1[k] = std::min(b, dims_[k] - 1);
    }
    if (outside) continue;
    found.clear();
    for (int cx = i0[0]; cx <= i1[0]; ++cx)
      for (int cy = i0[1]; cy <= i1[1]; ++cy)
        for (int cz = i0[2]; cz <= i1[2]; ++cz) {
          const std::size_t c = (static_cast<std::size_t>(cx) * dims_[1] + cy) * dims_[2] + cz;
          for (Index k = cell_start_[c]; k < cell_start_[c + 1]; ++k) found.push_back(cell_items_[k]);
        }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    for (Index t : found) {
      const auto& tri = mesh_.triangles[static_cast<std::size_t>(t)];
      int f;
      const Vec3 cp = triangle_closest_point_feature(x, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]],
                                                mesh_.vertices[tri[2]], f);
      if ((x - cp).squaredNorm() < cut * cut) out.push_back({static_cast<Index>(i), t});
    }
  }
}

void StlWall::evaluate(const SphereArrays& sp, std::span<const WallCandidate> cand,
                       std::span<WallContactGeom> out) const {
  struct Hit {
    std::size_t k;
    int feature;
    std::array<Index, 2> verts;  // feature vertices (edge: 2, vertex: verts[1] = -1)
  };
  std::vector<Hit> hits;
  std::size_t k = 0;
  while (k < cand.size()) {
    // all candidates of one sphere are contiguous (the engine sorts them by sphere)
    std::size_t e = k;
    const Index s = cand[k].sphere;
    while (e < cand.size() && cand[e].sphere == s) ++e;
    const Vec3 xw = sp.x[static_cast<std::size_t>(s)];
    const Vec3 x = motion_.inverse(xw, time_);
    const Real r = sp.radius[static_cast<std::size_t>(s)];
    const Real r_reach = r + contact_reach();  // a gap below the contact reach counts (overlap = -gap)
    hits.clear();
    for (std::size_t c = k; c < e; ++c) {
      WallContactGeom& g = out[c];
      g.touching = false;
      const auto& tri = mesh_.triangles[static_cast<std::size_t>(cand[c].feature)];
      int f;
      const Vec3 cp = triangle_closest_point_feature(x, mesh_.vertices[tri[0]], mesh_.vertices[tri[1]],
                                                mesh_.vertices[tri[2]], f);
      const Vec3 d = x - cp;
      const Real dist2 = d.squaredNorm();
      if (dist2 >= r_reach * r_reach || dist2 == 0) continue;
      const Real dist = std::sqrt(dist2);
      g.touching = true;
      g.overlap = r - dist;
      g.n = motion_.apply_direction(d / dist, time_);
      g.point = motion_.apply(cp, time_);
      g.wall_velocity = motion_.velocity_at(g.point, time_);
      g.part = 0;
      g.feature_key = cand[c].feature;
      std::array<Index, 2> v{-1, -1};
      if (f >= 1 && f <= 3) {
        v = {tri[static_cast<std::size_t>(f - 1)], tri[static_cast<std::size_t>(f % 3)]};
        if (v[0] > v[1]) std::swap(v[0], v[1]);
      } else if (f >= 4) {
        v = {tri[static_cast<std::size_t>(f - 4)], -1};
      }
      hits.push_back({c, f, v});
    }
    // Deduplicate edge/vertex contacts (see header).
    for (const Hit& h : hits) {
      if (h.feature == 0) continue;
      bool drop = false;
      for (const Hit& o : hits) {
        if (&o == &h) continue;
        if (o.feature == 0) {
          const auto& tri = mesh_.triangles[static_cast<std::size_t>(cand[o.k].feature)];
          auto has = [&](Index v) { return v < 0 || tri[0] == v || tri[1] == v || tri[2] == v; };
          if (has(h.verts[0]) && has(h.verts[1])) drop = true;
        } else if (o.verts == h.verts && cand[o.k].feature < cand[h.k].feature) {
          drop = true;
        }
        if (drop) break;
      }
      if (drop) out[h.k].touching = false;
    }
    k = e;
  }
}

Real StlWall::clearance(const Vec3& xw) const {
  if (!closed_) return std::numeric_limits<Real>::infinity();
  const Vec3 p = motion_.inverse(xw, time_);
  Real winding = 0, d2 = std::numeric_limits<Real>::infinity();
  for (const auto& t : mesh_.triangles) {
    const Vec3& a = mesh_.vertices[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh_.vertices[static_cast<std::size_t>(t[1])];
    const Vec3& c = mesh_.vertices[static_cast<std::size_t>(t[2])];
    int f;
    d2 = std::min(d2, (p - triangle_closest_point_feature(p, a, b, c, f)).squaredNorm());
    // solid angle of the triangle seen from p (Van Oosterom & Strackee 1983)
    const Vec3 ra = a - p, rb = b - p, rc = c - p;
    const Real la = ra.norm(), lb = rb.norm(), lc = rc.norm();
    const Real num = ra.dot(rb.cross(rc));
    const Real den = la * lb * lc + ra.dot(rb) * lc + rb.dot(rc) * la + rc.dot(ra) * lb;
    winding += 2 * std::atan2(num, den);
  }
  const Real d = std::sqrt(d2);
  return std::abs(winding) / (4 * kPi) > 0.5 ? d : -d;
}

Wall::Frame StlWall::frame() const {
  Frame f = drum_frame_;
  if (f.radius > 0) {  // the axis maps onto itself under the rotation; the origin is on it
    f.origin = motion_.apply(drum_frame_.origin, time_);
    f.axis = motion_.apply_direction(drum_frame_.axis, time_);
  }
  return f;
}

WallMesh StlWall::mesh() const {
  WallMesh m;
  m.vertices.reserve(mesh_.vertices.size());
  for (const auto& v : mesh_.vertices) m.vertices.push_back(motion_.apply(v, time_));
  m.triangles = mesh_.triangles;
  m.part.assign(mesh_.triangles.size(), 0);
  return m;
}

Real StlWall::surface_speed_bound() const {
  switch (motion_.type) {
    case Motion::Type::none: return 0;
    case Motion::Type::translation: return motion_.velocity.norm();
    case Motion::Type::rotation: return std::abs(motion_.omega) * max_arm_;
  }
  return 0;
}

}  // namespace granum
