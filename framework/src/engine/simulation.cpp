// The DEM engine core. See README.md in this folder for the data flow of one step.
#include "granum/engine/simulation.hpp"

#include "simulation_impl.hpp"
#include "granum/engine/usable_cpus.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>
#include <random>
#include <unordered_map>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granum/diagnostics.hpp"
#include "granum/kernels/rigid_rotation.hpp"
#include "granum/engine/time_step.hpp"
#include "granum/geometry/mass_properties.hpp"
#include "granum/kernels/mixing.hpp"

namespace granum {


// ------------------------------------------------------------------------------------------------ setup

void Simulation::Impl::prepare_shapes() {
  for (std::size_t k = 0; k < s.shapes.size(); ++k) {
    ShapeLibraryEntry& e = s.shapes[k];
    const std::string where = "shapes[" + std::to_string(k) + "]";
    if (e.material < 0 || e.material >= s.materials.size())
      throw ConfigError(SourceLocation{}, where + ".material", "shape class has no valid material");
    if (e.shape.radii.empty() || e.shape.radii.size() != e.shape.offsets.size())
      throw ConfigError(SourceLocation{}, where, "shape class needs as many sphere centres as radii (>= 1)");
    for (Real r : e.shape.radii)
      if (!(r > 0)) throw ConfigError(SourceLocation{}, where, "sphere radius must be positive");
    if (e.mass > 0) continue;
    const Real rho = s.materials[e.material].density;
    if (e.shape.radii.size() == 1) {  // exact
      const Real r = e.shape.radii[0];
      e.volume = 4.0 / 3.0 * kPi * r * r * r;
      e.mass = rho * e.volume;
      e.inertia = Vec3::Constant(0.4 * e.mass * r * r);
      e.shape.offsets[0] = Vec3::Zero();
      continue;
    }
    const MassProperties mp = union_mass_properties(e.shape.offsets, e.shape.radii, rho);
    e.volume = mp.volume;
    e.mass = mp.mass;
    e.inertia = mp.principal_moments;
    for (auto& o : e.shape.offsets) o = mp.principal_axes.transpose() * (o - mp.com);
  }
}

void Simulation::Impl::compute_time_step() {
  Real rmin = std::numeric_limits<Real>::infinity();
  Index mat_min = -1;
  for (const auto& e : s.shapes) {
    const Material& m = s.materials[e.material];
    for (Real r : e.shape.radii) {
      r_max = std::max(r_max, r);
      const Real tr = ::granum::rayleigh_time(r, m.density, m.shear_modulus, m.poisson_ratio);
      if (tr < t_rayleigh) {
        t_rayleigh = tr;
        rmin = r;
        mat_min = e.material;
      }
    }
  }
  if (s.dt_rayleigh_fraction > 0) {
    if (!std::isfinite(t_rayleigh))
      throw ConfigError(SourceLocation{}, "time_step", "a Rayleigh time step needs at least one shape class");
    dt = s.dt_rayleigh_fraction * t_rayleigh;
  } else {
    dt = s.dt;
  }
  if (!(dt > 0) || !std::isfinite(dt)) throw ConfigError(SourceLocation{}, "time_step", "time step must be positive");
  if (dt > t_rayleigh)
    throw ConfigError(SourceLocation{}, "time_step",
                      fmt::format("time step {:.4g} s exceeds the Rayleigh time {:.4g} s of the smallest sphere "
                                  "(r = {:.4g} m, material '{}'); use at most ~0.4 of it",
                                  dt, t_rayleigh, rmin, s.materials[mat_min].name));
  if (s.log && mat_min >= 0) {
    const Material& m = s.materials[mat_min];
    const Real e_star = m.youngs_modulus() / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
    const Real mass = m.density * 4.0 / 3.0 * kPi * rmin * rmin * rmin;
    const Real v = s.hertz_reference_speed;
    const Real tc = hertz_collision_time(0.5 * mass, 0.5 * rmin, e_star, v);
    s.log->info("time step {:.4g} s = {:.1f} % of the Rayleigh time {:.4g} s (smallest sphere r = {:.4g} m, {}); "
                "Hertz collision time of two such spheres at {:.3g} m/s: {:.4g} s ({:.0f} steps)",
                dt, 100.0 * dt / t_rayleigh, t_rayleigh, rmin, m.name, v, tc, tc / dt);
    if (dt > 0.30 * t_rayleigh * (1 + 1e-9))
      s.log->warn("the time step is {:.0f} % of the Rayleigh time, above the 30 % EDEM and LIGGGHTS practice: contacts "
                  "are resolved in fewer steps and the result (the AOR too) changes with dt",
                  100.0 * dt / t_rayleigh);
  }
}

// ------------------------------------------------------------------------------------------------ state

Real Simulation::Impl::update_sphere_range(std::size_t k0, std::size_t k1, bool measure) {
  const auto& b = st.bodies;
  auto& sp = st.spheres;
  Real m2 = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const Index f = b.first_sphere[k], n = b.n_spheres[k];
    const std::size_t f0 = static_cast<std::size_t>(f);
    if (n == 1 && lone[f0]) {
      sp.x[f0] = b.x[k];
      if (measure) m2 = max_keep_nan(m2, (sp.x[f0] - x_build[f0]).squaredNorm());
      continue;
    }
    const Mat3 R = b.q[k].toRotationMatrix();
    for (Index i = f; i < f + n; ++i) {
      const std::size_t ii = static_cast<std::size_t>(i);
      sp.x[ii] = b.x[k] + R * sp.offset[ii];
      if (measure) m2 = max_keep_nan(m2, (sp.x[ii] - x_build[ii]).squaredNorm());
    }
  }
  return m2;
}

void Simulation::Impl::update_spheres(bool measure) {
  const std::size_t nb = st.bodies.size();
  measure = measure && can_measure();
  std::fill(thread_m2.begin(), thread_m2.end(), 0.0);
#pragma omp parallel num_threads(nt(nb))
  {
    const auto [k0, k1] = body_range();
    thread_m2[static_cast<std::size_t>(thread_id())] = update_sphere_range(k0, k1, measure);
  }
  disp2 = max_displacement();
  disp_valid = measure;
}

// ------------------------------------------------------------------------------------------------ neighbours

bool Simulation::Impl::rebuild_due(Real m2) const {
  const Real d = std::sqrt(m2);
  Real wt = 0;
  for (std::size_t w = 0; w < wall_ptrs.size(); ++w)
    wt = std::max(wt, wall_travel[w] + wall_ptrs[w]->surface_speed_bound() * dt);
  // written so that a NaN displacement (a body gone non-finite) is due: the rebuild's grid then meets it and the
  // health check names the body at once, not at its next scheduled check
  return !(2.0 * d <= skin && d + wt <= skin);
}

void Simulation::Impl::record_check() {
  for (std::size_t w = 0; w < wall_ptrs.size(); ++w) wall_travel[w] += wall_ptrs[w]->surface_speed_bound() * dt;
  disp_valid = false;
}

bool Simulation::Impl::check_rebuild() {
  if (need_rebuild) {
    disp_valid = false;
    return true;
  }
  Real m2 = disp2;
  if (!disp_valid) {
    const auto& x = st.spheres.x;
    const std::size_t n = x.size();
    m2 = 0;  // (after a restore only: serial)
    for (std::size_t i = 0; i < n; ++i) m2 = max_keep_nan(m2, (x[i] - x_build[i]).squaredNorm());
  }
  const bool due = rebuild_due(m2);
  record_check();
  return due;
}

void Simulation::Impl::rebuild() {
  rebuild_bin();
#pragma omp parallel num_threads(nt(st.spheres.size()))
  rebuild_pairs();
  rebuild_merge();
}

void Simulation::Impl::rebuild_bin() {
  const auto& sp = st.spheres;
  const std::size_t n = sp.size();
  pair_blocks = 0;
  if (n <= 1) return;
  Vec3 lo = Vec3::Constant(std::numeric_limits<Real>::infinity()), hi = -lo;
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (!sp.x[i].allFinite()) {  // tested per sphere: min/max would silently skip a NaN
      finite = false;
      continue;
    }
    lo = lo.cwiseMin(sp.x[i]);
    hi = hi.cwiseMax(sp.x[i]);
  }
  // A non-finite position would make the grid meaningless: the health check names the body (and throws).
  if (!finite) maybe_check(true);
  if (!(hi - lo).allFinite()) lo = hi = Vec3::Zero();  // every position non-finite (the check did not throw)
  // The grid spans at most the domain of the instability check: a body that escaped (until the next check
  // reports it) falls into a boundary cell instead of stretching the grid over metres (exact distances are still
  // tested, so nothing spurious touches).
  if (domain_lo.allFinite() && domain_hi.allFinite()) {
    lo = lo.cwiseMax(domain_lo);
    hi = hi.cwiseMin(domain_hi).cwiseMax(lo);
  }
  // Cells grow until the grid has at most ~8 cells per sphere; counted in floating point, so a body far away
  // (about to be reported as out of the domain) cannot overflow the integer cell counts.
  Real c = cell;
  int* dims = grid_dims;
  for (;;) {
    Real total = 1;
    for (int k = 0; k < 3; ++k) total *= std::floor((hi[k] - lo[k]) / c) + 1;
    if (total <= static_cast<Real>(8 * n + 64)) break;
    c *= std::max<Real>(1.25, std::cbrt(total / static_cast<Real>(8 * n + 64)));
  }
  for (int k = 0; k < 3; ++k) dims[k] = static_cast<int>((hi[k] - lo[k]) / c) + 1;
  const std::size_t nc = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  sphere_cell.resize(n);
  cell_start.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int ix[3];
    for (int k = 0; k < 3; ++k) {  // a non-finite coordinate (only if the check did not throw) goes to cell 0
      const Real f = std::floor((sp.x[i][k] - lo[k]) / c);
      ix[k] = f >= 0 ? static_cast<int>(std::min<Real>(f, dims[k] - 1)) : 0;
    }
    const Index cid = static_cast<Index>((static_cast<std::size_t>(ix[0]) * dims[1] + ix[1]) * dims[2] + ix[2]);
    sphere_cell[i] = cid;
    ++cell_start[static_cast<std::size_t>(cid) + 1];
  }
  renumbered = false;
  if (s.reorder_every > 0 && n >= s.reorder_min_spheres && n_rebuilds % s.reorder_every == 0) reorder_bodies();
  for (std::size_t k = 0; k < nc; ++k) cell_start[k + 1] += cell_start[k];
  cell_items.resize(n);
  {
    std::vector<Index> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items[static_cast<std::size_t>(fill[static_cast<std::size_t>(sphere_cell[i])]++)] = static_cast<Index>(i);
  }
  // The pair search reads its candidates' centre, radius and body in cell order, from these copies: contiguous
  // loads instead of a gather through cell_items per candidate (most candidates are rejected: ~45 per pair found
  // in the wheat drum). Released after the search.
  cell_sphere.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t j = static_cast<std::size_t>(cell_items[q]);
    cell_sphere[q] = CellSphere{sp.x[j].x(), sp.x[j].y(), sp.x[j].z(), sp.radius[j],
                                st.bodies.id[static_cast<std::size_t>(sp.body[j])], static_cast<Index>(j)};
  }
  // pairs, each found from its sphere of the lower body id, in blocks of consecutive i (deterministic concatenation)
  pair_blocks = std::max<std::size_t>(1, std::min<std::size_t>(n / 256 + 1, 64 * static_cast<std::size_t>(threads)));
  block_pairs.resize(pair_blocks);
  pair_block_size = (n + pair_blocks - 1) / pair_blocks;
}

namespace {

// v[k] = old v[from[k]]
template <class T>
void permute(std::vector<T>& v, const std::vector<Index>& from) {
  std::vector<T> out(from.size());
  for (std::size_t k = 0; k < from.size(); ++k) out[k] = v[static_cast<std::size_t>(from[k])];
  v.swap(out);
}

}  // namespace

void Simulation::Impl::reorder_bodies() {
  // Bodies in the order of the cell of their middle sphere (ties: the present order, so the result depends on the
  // positions only). Spheres follow their bodies. Done while the cells are being built, from sphere_cell.
  BodyArrays& b = st.bodies;
  SphereArrays& sp = st.spheres;
  const std::size_t nb = b.size(), ns = sp.size();
  std::vector<Index> key(nb), order(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    key[k] = sphere_cell[static_cast<std::size_t>(b.first_sphere[k] + b.n_spheres[k] / 2)];
    order[k] = static_cast<Index>(k);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](Index p, Index q) { return key[static_cast<std::size_t>(p)] < key[static_cast<std::size_t>(q)]; });
  bool same = true;
  for (std::size_t k = 0; k < nb && same; ++k) same = order[k] == static_cast<Index>(k);
  if (same) return;
  // sphere s_new <- s_old (from), and the inverse (to) for the slots
  std::vector<Index> from, to(ns);
  from.reserve(ns);
  for (Index kb : order) {
    const Index f = b.first_sphere[static_cast<std::size_t>(kb)];
    for (Index s = f; s < f + b.n_spheres[static_cast<std::size_t>(kb)]; ++s) {
      to[static_cast<std::size_t>(s)] = static_cast<Index>(from.size());
      from.push_back(s);
    }
  }
  b.for_each_array([&](auto& a) { permute(a, order); });  // first_sphere and sp.body: recomputed below
  Index next = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    b.first_sphere[k] = next;
    next += b.n_spheres[k];
  }
  sp.for_each_array([&](auto& a) { permute(a, from); });
  permute(lone, from);
  permute(ccount, from);
  permute(x_build, from);
  permute(sphere_cell, from);
  for (std::size_t k = 0; k < nb; ++k)
    for (Index s = b.first_sphere[k]; s < b.first_sphere[k] + b.n_spheres[k]; ++s) sp.body[static_cast<std::size_t>(s)] = static_cast<Index>(k);
  // The present slots keep their history and orientation (i is the sphere of the lower body id), now under the new
  // sphere numbers; rebuild_merge sorts the ones it carries over.
  for (auto& i : pi) i = to[static_cast<std::size_t>(i)];
  for (auto& j : pj) j = to[static_cast<std::size_t>(j)];
  for (auto& c : wc) c.sphere = to[static_cast<std::size_t>(c.sphere)];
  renumbered = true;
  ++n_reorders;
}

void Simulation::Impl::rebuild_pairs() {
  const auto& sp = st.spheres;
  const std::size_t n = sp.size();
  const int* dims = grid_dims;
#pragma omp for schedule(dynamic)
  for (std::size_t bk = 0; bk < pair_blocks; ++bk) {
    auto& out = block_pairs[bk];
    out.clear();
    std::vector<Index> js;
    const std::size_t i0 = bk * pair_block_size, i1 = std::min(n, i0 + pair_block_size);
    for (std::size_t i = i0; i < i1; ++i) {
      const Index cid = sphere_cell[i];
      const int cz = cid % dims[2], cy = (cid / dims[2]) % dims[1], cx = cid / (dims[2] * dims[1]);
      const Vec3 xi = sp.x[i];
      const Real ri = sp.radius[i];
      const Index id_i = st.bodies.id[static_cast<std::size_t>(sp.body[i])];
      js.clear();
      // the three cells along z of each (x, y) column are consecutive in cell order: one range of candidates
      const int z0 = std::max(cz - 1, 0), z1 = std::min(cz + 1, dims[2] - 1);
      for (int ax = std::max(cx - 1, 0); ax <= std::min(cx + 1, dims[0] - 1); ++ax)
        for (int ay = std::max(cy - 1, 0); ay <= std::min(cy + 1, dims[1] - 1); ++ay) {
          const std::size_t col = (static_cast<std::size_t>(ax) * dims[1] + ay) * dims[2];
          const Index q1 = cell_start[col + static_cast<std::size_t>(z1) + 1];
          for (Index q = cell_start[col + static_cast<std::size_t>(z0)]; q < q1; ++q) {
            const CellSphere& c = cell_sphere[static_cast<std::size_t>(q)];
            // each pair once, from the sphere of the body with the lower id (not the lower index: a renumbering
            // must not turn a contact around, its history is oriented), and none within a body
            if (c.body_id <= id_i) continue;
            const Real cut = ri + c.r + skin;
            const Real dx = c.x - xi.x(), dy = c.y - xi.y(), dz = c.z - xi.z();
            if (dx * dx + dy * dy + dz * dz < cut * cut) js.push_back(c.index);
          }
        }
      std::sort(js.begin(), js.end());
      for (Index j : js) out.emplace_back(static_cast<Index>(i), j);
    }
  }
}

void Simulation::Impl::rebuild_merge() {
  const auto& sp = st.spheres;
  std::vector<CellSphere>().swap(cell_sphere);  // the search's copies (rebuild_bin): not kept between rebuilds
  std::vector<Index> npi, npj;
  {
    std::size_t total = 0;
    for (std::size_t bk = 0; bk < pair_blocks; ++bk) total += block_pairs[bk].size();
    npi.reserve(total);
    npj.reserve(total);
    for (std::size_t bk = 0; bk < pair_blocks; ++bk) {
      for (auto& pr : block_pairs[bk]) {
        npi.push_back(pr.first);
        npj.push_back(pr.second);
      }
      std::vector<std::pair<Index, Index>>().swap(block_pairs[bk]);  // release: lowers the peak memory of the next rebuild
    }
  }
  // wall candidates
  std::vector<WallCandidate> nwc;
  std::vector<std::size_t> nwb(wall_ptrs.size() + 1, 0);
  std::vector<WallCandidate> tmp;
  for (std::size_t w = 0; w < wall_ptrs.size(); ++w) {
    tmp.clear();
    wall_ptrs[w]->find_candidates(sp, skin, tmp);
    std::sort(tmp.begin(), tmp.end(), [](const WallCandidate& a, const WallCandidate& b) {
      return key_less(a.sphere, a.feature, b.sphere, b.feature);
    });
    tmp.erase(std::unique(tmp.begin(), tmp.end(),
                          [](const WallCandidate& a, const WallCandidate& b) {
                            return a.sphere == b.sphere && a.feature == b.feature;
                          }),
              tmp.end());
    nwc.insert(nwc.end(), tmp.begin(), tmp.end());
    nwb[w + 1] = nwc.size();
  }
  // carry history over by merging sorted keys, into the compact per-chunk layout of the new slots (in slot order)
  const std::size_t NP = npi.size(), NS = NP + nwc.size();
  std::vector<std::int32_t> noidx(NS, -1);
  std::vector<std::vector<Real>> nch((NS >> chunk_shift) + 1);
  if (H > 0) {
    const std::size_t h = static_cast<std::size_t>(H);
    const auto carry = [&](std::size_t old_slot, std::size_t new_slot) {
      const Real* src = history_of(old_slot);
      if (!src) return;
      auto& dst = nch[new_slot >> chunk_shift];
      noidx[new_slot] = static_cast<std::int32_t>(dst.size() / h);
      dst.insert(dst.end(), src, src + h);
    };
    // the old slots that have a history, in key order (after a renumbering their keys are new: sorted here)
    std::vector<std::size_t> old;
    for (std::size_t a = 0; a < pi.size(); ++a)
      if (history_of(a)) old.push_back(a);
    if (renumbered)
      std::sort(old.begin(), old.end(), [&](std::size_t a, std::size_t c) { return key_less(pi[a], pj[a], pi[c], pj[c]); });
    std::size_t o = 0;
    for (std::size_t k = 0; k < NP && o < old.size(); ++k) {
      while (o < old.size() && key_less(pi[old[o]], pj[old[o]], npi[k], npj[k])) ++o;
      if (o < old.size() && pi[old[o]] == npi[k] && pj[old[o]] == npj[k]) carry(old[o], k);
    }
    if (!wall_begin.empty()) {
      for (std::size_t w = 0; w < wall_ptrs.size(); ++w) {
        const auto wkey_less = [&](std::size_t a, std::size_t c) {
          return key_less(wc[a].sphere, wc[a].feature, wc[c].sphere, wc[c].feature);
        };
        old.clear();
        for (std::size_t a = wall_begin[w]; a < wall_begin[w + 1]; ++a)
          if (history_of(P() + a)) old.push_back(a);
        if (renumbered) std::sort(old.begin(), old.end(), wkey_less);
        o = 0;
        for (std::size_t k = nwb[w]; k < nwb[w + 1] && o < old.size(); ++k) {
          const WallCandidate& c = nwc[k];
          while (o < old.size() && key_less(wc[old[o]].sphere, wc[old[o]].feature, c.sphere, c.feature)) ++o;
          if (o < old.size() && wc[old[o]].sphere == c.sphere && wc[old[o]].feature == c.feature) carry(P() + old[o], NP + k);
        }
      }
    }
  }
  pi.swap(npi);
  pj.swap(npj);
  wc.swap(nwc);
  wall_begin.swap(nwb);
  chunk_hist.swap(nch);
  oidx.swap(noidx);
  touch.assign(NS, 2);
  wg.resize(wc.size());
  x_build = sp.x;
  std::fill(wall_travel.begin(), wall_travel.end(), 0.0);
  need_rebuild = false;
  force_pass_ready = false;  // new slots: the next force pass prepares its chunks
  disp_valid = false;  // displacements count from this build now
  ++n_rebuilds;
}

// ------------------------------------------------------------------------------------------------ forces

void Simulation::Impl::evaluate_walls(std::size_t w0, std::size_t w1, Scratch& sc) {
  for (std::size_t g = 0; g < wall_ptrs.size(); ++g) {
    const std::size_t gb = wall_begin[g], ge = wall_begin[g + 1];
    const std::size_t a = std::max(w0, gb), e = std::min(w1, ge);
    if (a >= e) continue;
    // whole spheres: widen [a, e) to the first and last candidate of its end spheres (within this wall's group)
    std::size_t lo = a, hi = e;
    while (lo > gb && wc[lo].sphere == wc[lo - 1].sphere) --lo;
    while (hi < ge && wc[hi].sphere == wc[hi - 1].sphere) ++hi;
    if (sc.geom.size() < hi - lo) sc.geom.resize(hi - lo);  // grows once; no allocation in the steady state
    wall_ptrs[g]->evaluate(st.spheres, std::span<const WallCandidate>(wc.data() + lo, hi - lo),
                           std::span<WallContactGeom>(sc.geom.data(), hi - lo));
    std::copy(sc.geom.begin() + static_cast<std::ptrdiff_t>(a - lo), sc.geom.begin() + static_cast<std::ptrdiff_t>(e - lo),
              wg.begin() + static_cast<std::ptrdiff_t>(a));
  }
}

void Simulation::Impl::process_chunk(std::size_t chunk_id, Scratch& sc, const StepContext& ctx, Real& energy) {
  energy = 0;
  const std::size_t begin = chunk_id << chunk_shift, end = std::min(nslots(), (chunk_id + 1) << chunk_shift);
  std::vector<ContactForce>& co = chunk_out[chunk_id];
  co.clear();
  const auto& sp = st.spheres;
  const auto& b = st.bodies;
  const std::size_t np = P();
  const std::size_t h = static_cast<std::size_t>(H);
  if (end > np) evaluate_walls(std::max(begin, np) - np, end - np, sc);
  // The chunk's sphere pairs that touch, in slot order, found without a branch per slot: about one neighbour slot
  // in five touches, a branch on it mispredicts often, and most slots need nothing more than this test. A slot that
  // does not touch has no history any more (not stored: it is zero).
  const std::size_t pend = std::min(end, np);
  // The lever arm from the body COM of sphere i to the contact point, d away from the sphere's centre (|d| = |c|),
  // and its length. For a lone sphere (centre = COM) exactly d and |c|: no square root.
  const auto lever = [&](std::size_t i, std::size_t bi, const Vec3& d, Real c, Real& arm) -> Vec3 {
    if (lone[i]) {
      arm = std::abs(c);
      return d;
    }
    const Vec3 p = sp.x[i] + d - b.x[bi];
    arm = p.norm();
    return p;
  };
  std::size_t n = 0;
  for (std::size_t k = begin; k < pend; ++k) {
    const std::size_t i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
    const Real rs = sp.radius[i] + sp.radius[j];
    const Real d2 = (sp.x[i] - sp.x[j]).squaredNorm();
    const bool touching = (d2 < rs * rs) & (d2 != 0);
    touch[k] = static_cast<std::uint8_t>(touch[k] * touching);
    sc.slot[n] = static_cast<Index>(k);
    n += touching;
  }
  const std::size_t n_pairs = n;
  for (std::size_t q = 0; q < n_pairs; ++q) {
    ContactIn c;
    const std::size_t k = static_cast<std::size_t>(sc.slot[q]);
    const std::size_t i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
    const Vec3 d = sp.x[i] - sp.x[j];
    const Real ri = sp.radius[i], rj = sp.radius[j];
    const Real rs = ri + rj;
    const Real dist = std::sqrt(d.squaredNorm());
    c.n = d * (1.0 / dist);
    c.overlap = rs - dist;
    const std::size_t bi = static_cast<std::size_t>(sp.body[i]), bj = static_cast<std::size_t>(sp.body[j]);
    const Real ci = ri - 0.5 * c.overlap, cj = rj - 0.5 * c.overlap;  // the contact point is -c_i n / +c_j n away
    const Vec3 pci = lever(i, bi, -ci * c.n, ci, c.arm_i), pcj = lever(j, bj, cj * c.n, cj, c.arm_j);
    c.v_rel = (b.v[bi] + b.omega[bi].cross(pci)) - (b.v[bj] + b.omega[bj].cross(pcj));
    c.omega_i = b.omega[bi];
    c.omega_j = b.omega[bj];
    c.r_i = ri;
    c.r_j = rj;
    c.r_eff = ri * rj / rs;
    c.m_eff = b.mass[bi] * b.mass[bj] / (b.mass[bi] + b.mass[bj]);
    c.pair = sp.material[i] * nm + sp.material[j];
    c.wall = false;
    sc.in[q / kContactBlock].set(static_cast<int>(q % kContactBlock), c);
    // gathered from this chunk's compact history before the kernel; written back over it after
    if (h) history_into(k, sc.hist.data() + q * h);
  }
  for (std::size_t k = std::max(begin, np); k < end; ++k) {
    const std::size_t w = k - np;
    const WallContactGeom& g = wg[w];
    if (!g.touching) {
      if (touch[k]) touch[k] = 0;
      continue;
    }
    ContactIn c;
    const std::size_t i = static_cast<std::size_t>(wc[w].sphere);
    const std::size_t bi = static_cast<std::size_t>(sp.body[i]);
    const Real ri = sp.radius[i];
    c.n = g.n;
    c.overlap = g.overlap;
    const Real ci = ri - 0.5 * g.overlap;
    const Vec3 pci = lever(i, bi, -ci * g.n, ci, c.arm_i);
    c.v_rel = b.v[bi] + b.omega[bi].cross(pci) - g.wall_velocity;
    c.omega_i = b.omega[bi];
    c.omega_j.setZero();
    c.r_i = ri;
    c.r_j = 0;
    c.r_eff = ri;
    c.m_eff = b.mass[bi];
    c.arm_j = 0;
    // wall index: find the group of slot w (few walls: linear scan)
    std::size_t wi = 0;
    while (w >= wall_begin[wi + 1]) ++wi;
    c.pair = sp.material[i] * nm + wall_part_mat[wi][static_cast<std::size_t>(g.part)];
    c.wall = true;
    sc.in[n / kContactBlock].set(static_cast<int>(n % kContactBlock), c);
    sc.slot[n] = static_cast<Index>(k);
    if (h) history_into(k, sc.hist.data() + n * h);
    ++n;
  }
  if (n == 0) {
    if (h) chunk_hist[chunk_id].clear();
    chunk_lo[chunk_id] = std::numeric_limits<Index>::max();  // no touching contact: skipped by every reduction
    chunk_hi[chunk_id] = -1;
    return;
  }
  const std::size_t nb = contact_blocks(n);
  // cleared for a model that adds to them (ContactModelInfo::overwrites_outputs); one memset for all blocks:
  // fill_n copied a zero block per block with `rep movsq` (8 % of this function)
  static_assert(std::is_trivially_copyable_v<ContactOutBlock>);
  if (!overwrite_outputs) std::memset(static_cast<void*>(sc.out.data()), 0, nb * sizeof(ContactOutBlock));
  ContactBatch batch;
  batch.in = std::span<const ContactInBlock>(sc.in.data(), nb);
  batch.out = std::span<ContactOutBlock>(sc.out.data(), nb);
  batch.count = n;
  batch.history = h ? sc.hist.data() : nullptr;
  batch.history_stride = H;
  batch.history_offset = 0;
  batch.overwrite = overwrite_outputs;
  s.contact->compute(batch, ctx);
  Real e = 0;
  co.resize(n);  // grows to the largest chunk once; no allocation in the steady state
  Index lo = std::numeric_limits<Index>::max(), hi = -1;  // the chunk's lowest and highest sphere (chunk_lo/hi)
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t k = static_cast<std::size_t>(sc.slot[q]);
    // straight from the block's arrays: a ContactOut in between went through the stack and stalled the loads
    // that read it back (9 % of this function)
    const ContactOutBlock& ob = sc.out[q / kContactBlock];
    const std::size_t l = q % kContactBlock;
    e += ob.energy[l];
    const Index i = k < np ? pi[k] : wc[k - np].sphere, j = k < np ? pj[k] : Index{-1};
    ContactForce& f = co[q];
    for (int d = 0; d < 3; ++d) {
      f.f[d] = ob.force[d][l];
      f.ti[d] = ob.torque_i[d][l];
      f.tj[d] = ob.torque_j[d][l];
    }
    f.i = i;
    f.j = j;
    lo = std::min(lo, j < 0 ? i : std::min(i, j));
    hi = std::max(hi, std::max(i, j));
    oidx[k] = static_cast<std::int32_t>(q);
    touch[k] = 1;
  }
  if (h) chunk_hist[chunk_id].assign(sc.hist.begin(), sc.hist.begin() + static_cast<std::ptrdiff_t>(n * h));
  chunk_lo[chunk_id] = lo;
  chunk_hi[chunk_id] = hi;
  energy = e;
}

int Simulation::Impl::team() const {
  // Small systems run serially: a team costs more than their work.
  const bool large = st.spheres.size() >= static_cast<std::size_t>(chunk) / 2 || nslots() > static_cast<std::size_t>(chunk);
  return large ? threads : 1;
}

void Simulation::Impl::begin_region() {
  region_error = nullptr;
  std::fill(thread_m2.begin(), thread_m2.end(), 0.0);
  std::fill(thread_cpp.begin(), thread_cpp.end(), 0);
  std::fill(thread_cpw.begin(), thread_cpw.end(), 0);
  std::fill(body_seconds.begin(), body_seconds.end(), 0.0);
}

void Simulation::Impl::end_region() {
  if (region_error) std::rethrow_exception(std::exchange(region_error, nullptr));
  n_pp = n_pw = 0;
  for (std::size_t t = 0; t < thread_cpp.size(); ++t) {
    n_pp += thread_cpp[t];
    n_pw += thread_cpw[t];
  }
}

void Simulation::Impl::prepare_force_pass() {
  force_pass_ready = true;
  const std::size_t cs = static_cast<std::size_t>(chunk);
  n_chunks = (nslots() + cs - 1) / cs;
  chunk_energy.resize(n_chunks);
  chunk_lo.resize(n_chunks);
  chunk_hi.resize(n_chunks);
  if (chunk_out.size() < n_chunks) chunk_out.resize(n_chunks);
  if (chunk_hist.size() < n_chunks) chunk_hist.resize(n_chunks);
  assign_chunks(team());
}

void Simulation::Impl::assign_chunks(int team_threads) {
  // Thread t computes the chunks [chunk_begin[t], chunk_begin[t + 1]) and owns the bodies [body_split[t],
  // body_split[t + 1]): the bodies of the spheres whose pair slots lie in those chunks (pairs are sorted by their
  // first sphere), so a thread's contacts are mostly those of its own bodies. The cut between two threads is the
  // chunk boundary that best balances their work, counted as slots + kSphereWork per sphere (the per-sphere work of
  // a step: integration, sphere update, reduction). Wall slots follow the pairs; their chunks go to the last thread.
  // An equal split of the bodies instead left thread 0 with 1.6x the slots of thread 1 in drum_spheres: a pair is
  // listed under the sphere of the lower body id, and ids ascend along the renumbered order.
  constexpr Real kSphereWork = 1.5;  // slots' worth of work per sphere (1-thread drum_spheres profile)
  const std::size_t nt = static_cast<std::size_t>(team_threads), nb = st.bodies.size(), ns = st.spheres.size();
  const std::size_t np = P(), nsl = nslots();
  // the first sphere of chunk c's slots, and the work before it
  const auto first_sphere_of = [&](std::size_t c) -> std::size_t {
    const std::size_t k = c << chunk_shift;
    return k < np ? static_cast<std::size_t>(pi[k]) : ns;
  };
  const auto work_before = [&](std::size_t c) {
    return static_cast<Real>(std::min(nsl, c << chunk_shift)) + kSphereWork * static_cast<Real>(first_sphere_of(c));
  };
  const Real total = static_cast<Real>(nsl) + kSphereWork * static_cast<Real>(ns);
  chunk_begin.assign(nt + 1, n_chunks);
  body_split.assign(nt + 1, nb);
  chunk_begin[0] = 0;
  body_split[0] = 0;
  std::size_t c = 0;
  for (std::size_t t = 1; t < nt; ++t) {
    const Real target = total * static_cast<Real>(t) / static_cast<Real>(nt);
    while (c < n_chunks && work_before(c + 1) <= target) ++c;
    if (c < n_chunks && target - work_before(c) > work_before(c + 1) - target) ++c;  // the nearer boundary
    chunk_begin[t] = c;
    const std::size_t s0 = first_sphere_of(c);
    // the body of that sphere starts the next thread's bodies (a clump cut by the boundary goes with it)
    body_split[t] = s0 < ns ? static_cast<std::size_t>(st.spheres.body[s0]) : nb;
    body_split[t] = std::max(body_split[t], body_split[t - 1]);
  }
  if (chunk_queue.size() < nt) chunk_queue = std::vector<ChunkQueue>(nt);
  for (std::size_t t = 0; t < nt; ++t) chunk_queue[t].front_back.store(0, std::memory_order_relaxed);
}

void Simulation::Impl::balance_bodies() {
  // The threads' body work (sums, kick, drift, sphere update: ~30 % of a step) is split in fixed ranges, and the
  // barrier before the contacts waits for the slowest. The two cores of the development machine do not run at
  // the same speed (one took 15-30 % longer for the same work, and which one changed from run to run): an equal
  // split left the faster thread waiting 33-111 us a step on average. So each thread's time per body is measured every step
  // (smoothed over ~8 steps) and the bodies split in proportion to the speeds. The contacts are balanced by
  // stealing chunks (run_chunks), and no result depends on which thread does what: the same bits.
  const std::size_t nt = body_split.size() - 1, nb = st.bodies.size();
  if (nt < 2 || owner_team() != team_size() || body_split.back() != nb) return;
  if (body_cost.size() != nt) body_cost.assign(nt, 0.0);
  Real speed_sum = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t n = body_split[t + 1] - body_split[t];
    if (n == 0 || !(body_seconds[t] > 0)) return;  // nothing measured this step: keep the split
    const Real c = body_seconds[t] / static_cast<Real>(n);
    body_cost[t] = body_cost[t] > 0 ? body_cost[t] + 0.125 * (c - body_cost[t]) : c;
    speed_sum += 1 / body_cost[t];
  }
  Real before = 0;
  for (std::size_t t = 1; t < nt; ++t) {
    before += 1 / body_cost[t - 1];
    const std::size_t cut = static_cast<std::size_t>(std::llround(static_cast<Real>(nb) * before / speed_sum));
    body_split[t] = std::clamp(cut, body_split[t - 1], nb);
  }
}

void Simulation::Impl::run_chunks(Scratch& sc, const StepContext& ctx) {
  const std::size_t nt = static_cast<std::size_t>(owner_team()), me = static_cast<std::size_t>(thread_id());
  const auto pack = [](std::size_t f, std::size_t b) { return static_cast<std::uint64_t>(f) | (static_cast<std::uint64_t>(b) << 32); };
  // The queue of the last pass is empty (every chunk was taken); a thief that reads it before its owner refills it
  // finds nothing to steal, which is safe.
  std::atomic<std::uint64_t>& mine = chunk_queue[me].front_back;
  mine.store(pack(chunk_begin[me], chunk_begin[me + 1]), std::memory_order_relaxed);
  // take one chunk of queue q, from the front (own) or the back (stolen); false when it is empty
  const auto take = [&](std::atomic<std::uint64_t>& q, bool front, std::size_t& c) {
    std::uint64_t v = q.load(std::memory_order_relaxed);
    for (;;) {
      const std::size_t f = v & 0xffffffffu, b = v >> 32;
      if (f >= b) return false;
      const std::uint64_t w = front ? pack(f + 1, b) : pack(f, b - 1);
      if (q.compare_exchange_weak(v, w, std::memory_order_relaxed)) {
        c = front ? f : b - 1;
        return true;
      }
    }
  };
  std::size_t c = 0;
  while (take(mine, true, c)) process_chunk(c, sc, ctx, chunk_energy[c]);
  // then the other threads' chunks, each run from its back (its owner works from the front), the previous thread's
  // first: the back of its run borders this thread's bodies
  for (std::size_t d = 1; d < nt; ++d) {
    std::atomic<std::uint64_t>& other = chunk_queue[(me + nt - d) % nt].front_back;
    while (take(other, false, c)) process_chunk(c, sc, ctx, chunk_energy[c]);
  }
}

void Simulation::Impl::forces_in_region(const StepContext& ctx) {
  // Most steps: the displacement is known and no rebuild is due. Every thread takes that decision from the same
  // shared data (nothing writes it before the contacts' barrier), so the contacts start without a barrier; the check
  // is recorded (wall travel) after that barrier, when nobody reads it any more.
  const bool known = pending_disp ? pending_disp_valid : disp_valid;
  const Real m2 = pending_disp ? max_displacement() : disp2;
  const bool fast = force_pass_ready && !need_rebuild && known && !rebuild_due(m2);
  if (!fast) {
    // The serial parts run on the master thread (`master` + barrier, not `single`): they allocate the new lists,
    // and glibc gives each thread its own arena, so allocating them on whichever thread came first scattered the
    // lists over two arenas (measured: 2-thread peak RSS 1327 instead of 1027 B/sphere at 60 000 spheres).
#pragma omp barrier
#pragma omp master
    {
      if (pending_disp) {
        disp2 = m2;
        disp_valid = pending_disp_valid;
        pending_disp = false;
      }
      try {
        rebuild_now = check_rebuild();
        if (rebuild_now) rebuild_bin();
        else prepare_force_pass();
      } catch (...) {
        region_error = std::current_exception();
      }
    }
#pragma omp barrier
    if (region_error) return;
    if (rebuild_now) {
      rebuild_pairs();
#pragma omp master
      {
        try {
          rebuild_merge();
          prepare_force_pass();
        } catch (...) {
          region_error = std::current_exception();
        }
      }
#pragma omp barrier
      if (region_error) return;
    }
  }
  // contacts in chunks, each by its owner (assign_chunks); the outputs do not depend on which thread computes them
  Scratch& sc = scratch[static_cast<std::size_t>(thread_id())];
  if (owner_team() == team_size()) {
    run_chunks(sc, ctx);
#pragma omp barrier
  } else {
#pragma omp for schedule(dynamic)
    for (std::size_t c = 0; c < n_chunks; ++c) process_chunk(c, sc, ctx, chunk_energy[c]);
  }
  // in chunk order, so the sum does not depend on which thread took which chunk; on the master thread, which
  // writes every flag of the rebuild check between steps (advance): one thread, one program order, no race
  if (thread_id() == 0) {
    elastic_energy = 0;
    for (Real e : chunk_energy) elastic_energy += e;
    if (fast) {
      pending_disp = false;
      record_check();
    }
  }
}

void Simulation::Impl::reduce_bodies(std::size_t b0, std::size_t b1, long long& pp, long long& pw) {
  // Fixed-order reduction. This thread owns bodies [b0, b1), i.e. spheres [s0, s1) (a body's spheres are
  // consecutive). It reads every touching contact of the pass in slot order (the chunks' compact outputs) and adds
  // those of its spheres to their bodies, so each body receives its contacts in slot order whatever the thread
  // count: the sums are the same bit for bit. Reading the touching contacts only (about one neighbour slot in five
  // to ten) replaced a walk over every sphere's neighbour slots that tested each for contact (24 % of drum_wheat).
  auto& sp = st.spheres;
  auto& b = st.bodies;
  const std::size_t nb = b.size(), ns = sp.size();
  const Index s0 = b0 < nb ? b.first_sphere[b0] : static_cast<Index>(ns);
  const Index s1 = b1 < nb ? b.first_sphere[b1] : static_cast<Index>(ns);
  const auto owned = [&](Index i) {  // i in [s0, s1); false for a wall contact's j = -1
    return static_cast<std::uint32_t>(i - s0) < static_cast<std::uint32_t>(s1 - s0);
  };
  for (std::size_t kb = b0; kb < b1; ++kb) {
    b.force[kb].setZero();
    b.torque[kb].setZero();
  }
  std::fill(ccount.begin() + s0, ccount.begin() + s1, 0);
  // The force f on sphere i and its torque t about the sphere centre, moved to the body's centre of mass (a lone
  // sphere is its body's centre: no lever arm).
  const auto add = [&](Index i, const Vec3& f, const Vec3& t) {
    const std::size_t ii = static_cast<std::size_t>(i), bi = static_cast<std::size_t>(sp.body[ii]);
    b.force[bi] += f;
    if (lone[ii]) b.torque[bi] += t;
    else b.torque[bi] += t + (sp.x[ii] - b.x[bi]).cross(f);
    ++ccount[ii];
  };
  long long cpp = 0, cpw = 0;
  for (std::size_t c = 0; c < n_chunks; ++c) {
    if (chunk_hi[c] < s0 || chunk_lo[c] >= s1) continue;  // none of this thread's spheres: not read at all
    for (const ContactForce& o : chunk_out[c]) {
      if (owned(o.i)) {
        add(o.i, o.f, o.ti);
        if (o.j < 0) ++cpw;
        else ++cpp;
      }
      if (owned(o.j)) add(o.j, -o.f, o.tj);
    }
  }
  const Vec3 g = s.gravity;
  for (std::size_t kb = b0; kb < b1; ++kb) b.force[kb] += b.mass[kb] * g;
  pp = cpp;
  pw = cpw;
}

void Simulation::Impl::compute_forces(Real t_force) {
  for (auto& w : s.walls) w->set_time(t_force);
  const StepContext ctx{dt, t_force, step};
  begin_region();
#pragma omp parallel num_threads(team())
  {
    forces_in_region(ctx);
    if (!region_error) {
      const auto [b0, b1] = body_range();
      const std::size_t t = static_cast<std::size_t>(thread_id());
      reduce_bodies(b0, b1, thread_cpp[t], thread_cpw[t]);
    }
  }
  end_region();
}

void Simulation::Impl::advance(long long n_steps) {
  // One parallel region for the n steps: a region's start wakes the other threads and its end waits for them,
  // which cost as much as a barrier each (sleeping threads, OMP_WAIT_POLICY=passive); per step only the two
  // barriers the data need remain: the sphere positions before the contacts, the contact outputs before the sums.
  // Everything serial between two steps (clock, wall poses, the rebuild check's flags) is done by the master
  // thread, in its program order, where no other thread reads it (between its sums and the next positions'
  // barrier); each thread keeps its own copy of the clock, advanced by the same additions, for the step context.
  BodyArrays& b = st.bodies;
  const Integrator& integ = *s.integrator;
  begin_region();
  // Second order: bodies drift before the force, whose rebuild check uses the displacement measured right there.
  // First order: they drift after it; the displacement measured then serves the next step's check.
  const bool measure_first = second_order && can_measure();
  const long long step0 = step;
  pending_disp = second_order;
  pending_disp_valid = measure_first;
  for (auto& w : s.walls) w->set_time(second_order ? time + dt : time);
#pragma omp parallel num_threads(team())
  {
    const std::size_t t = static_cast<std::size_t>(thread_id());
    Real clock = time;
    std::chrono::steady_clock::time_point body_start;
    for (long long k = 0; k < n_steps; ++k) {
      const Real t_force = second_order ? clock + dt : clock;
      const StepContext ctx{dt, t_force, step0 + k};
      if (k > 0 && t == 0) {
        for (auto& w : s.walls) w->set_time(t_force);
        // after a step the lists are current (can_measure()): this step's displacement is in thread_m2 (first
        // order: measured after the last drift; second order: measured below)
        pending_disp = true;
        pending_disp_valid = true;
      }
      {
        const auto [b0, b1] = body_range();
        integ.pre_force(b, dt, b0, b1);
        if (second_order) thread_m2[t] = update_sphere_range(b0, b1, k > 0 || measure_first);
      }
      if (k > 0) body_seconds[t] = std::chrono::duration<double>(std::chrono::steady_clock::now() - body_start).count();
      // every thread's positions and displacement are in place after this barrier; forces_in_region combines them
      if (second_order || k > 0) {
#pragma omp barrier
      }
      // no thread reads the body split until the contacts' barrier: the master may move it now
      if (k > 0 && t == 0) balance_bodies();
      forces_in_region(ctx);
      if (region_error) break;  // set before a barrier that every thread passed: all leave at the same step
      body_start = std::chrono::steady_clock::now();  // this thread's body work: sums, kick, drift, sphere update
      // the split may be new: a rebuild in the force pass re-balances it (every thread passed a barrier since)
      const auto [b0, b1] = body_range();
      reduce_bodies(b0, b1, thread_cpp[t], thread_cpw[t]);
      integ.post_force(b, dt, b0, b1);
      // first order: the drift was in post_force; can_measure() is true here (the force pass has rebuilt if needed)
      if (!second_order) thread_m2[t] = update_sphere_range(b0, b1, true);
      clock += dt;
      if (t == 0) {
        time = clock;
        ++step;
      }
    }
  }
  end_region();
  if (!second_order) {
    disp2 = max_displacement();
    disp_valid = true;
  }
}

void Simulation::Impl::fill_view() const {
  view.state = &st;
  view.walls = &wall_ptrs;
  view.wall_names = &s.wall_names;
  view.materials = &s.materials;
  view.shapes = &s.shapes;
  view.contact_count = &ccount;
  view.time = time;
  view.dt = dt;
  view.step = step;
  view.gravity = s.gravity;
  view.output_dir = s.output_dir;
  view.log = s.log;
  Real et = 0, er = 0;
  const auto& b = st.bodies;
  for (std::size_t k = 0; k < b.size(); ++k) {
    et += 0.5 * b.mass[k] * b.v[k].squaredNorm();
    er += 0.5 * b.L[k].dot(b.omega[k]);
  }
  view.kinetic_energy = et;
  view.rotational_energy = er;
  view.elastic_energy = elastic_energy;
  view.n_contacts = n_pp;
  view.n_wall_contacts = n_pw;
  view.pouring = false;
  for (const auto& ins : s.inserters) view.pouring = view.pouring || ins->active(time);
}

void Simulation::Impl::refresh_ins_hash() {
  if (ins_hash_step == step && ins_hash_n == st.spheres.size()) return;
  ins_hash.clear();
  for (std::size_t i = 0; i < st.spheres.size(); ++i) ins_hash[hash_key(st.spheres.x[i])].push_back(static_cast<Index>(i));
  ins_hash_step = step;
  ins_hash_n = st.spheres.size();
}

// ------------------------------------------------------------------------------------------------ Simulation

Simulation::Simulation(SimulationSetup setup) : p_(std::make_unique<Impl>()) {
  Impl& m = *p_;
  m.s = std::move(setup);
  SimulationSetup& s = m.s;
  if (!s.contact) throw ConfigError(SourceLocation{}, "contact", "no contact model");
  // The integrators are plugins (plugins/integrator/*); a scenario always names one (default euler).
  if (!s.integrator) throw ConfigError(SourceLocation{}, "integrator", "no integrator");
  m.second_order = s.integrator->order() >= 2;
  if (s.interactions.n_materials() != s.materials.size()) {
    // a default-constructed table: every pair takes the schema defaults
    if (s.interactions.n_materials() == 0) s.interactions = InteractionTable(s.materials.size());
    else throw ConfigError(SourceLocation{}, "interactions", "interaction table size does not match the materials");
  }
  m.nm = s.materials.size();
#ifdef _OPENMP
  if (s.threads > 1024)
    throw ConfigError(SourceLocation{}, "simulation.threads",
                      fmt::format("{} threads asked for; at most 1024 (0 = the {} CPUs this process may use)", s.threads,
                                  usable_cpus()));
  m.threads = s.threads > 0 ? s.threads : usable_cpus();
#else
  m.threads = 1;
#endif
  // a power of two >= 64, so that a slot's chunk is a shift away (the reduction looks it up per contact)
  m.chunk_shift = 6;
  while ((1 << m.chunk_shift) < s.contact_chunk && m.chunk_shift < 24) ++m.chunk_shift;
  m.chunk = 1 << m.chunk_shift;
  m.prepare_shapes();
  m.compute_time_step();
  Real rmin = std::numeric_limits<Real>::infinity();
  for (const auto& e : s.shapes)
    for (Real r : e.shape.radii) rmin = std::min(rmin, r);
  if (!std::isfinite(rmin)) rmin = 1e-3;
  if (s.reorder_every < 0) throw ConfigError(SourceLocation{}, "reorder_every", "must be >= 0 (0 = never)");
  m.skin = s.skin > 0 ? s.skin : 0.4 * rmin;
  m.cell = s.cell_size > 0 ? s.cell_size : 2.0 * std::max(m.r_max, rmin) + m.skin;
  m.ins_cell = 2.0 * std::max(m.r_max, rmin);
  const ContactModelInfo info = s.contact->info();
  m.H = info.history_doubles;
  m.overwrite_outputs = info.overwrites_outputs;
  s.contact->prepare(s.materials, s.interactions);
  s.wall_names.resize(s.walls.size());
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    if (!s.walls[w]) throw ConfigError(SourceLocation{}, "walls", "empty wall");
    if (s.wall_names[w].empty()) s.wall_names[w] = "wall" + std::to_string(w);
    m.wall_ptrs.push_back(s.walls[w].get());
    std::vector<Index> mats;
    for (const auto& part : s.walls[w]->parts()) {
      if (part.material < 0 || part.material >= m.nm)
        throw ConfigError(SourceLocation{}, "walls." + s.wall_names[w] + "." + part.name,
                          "wall part has no valid material");
      mats.push_back(part.material);
    }
    m.wall_part_mat.push_back(std::move(mats));
    s.walls[w]->set_time(0);
  }
  m.wall_travel.assign(s.walls.size(), 0.0);
  if (s.checkpoint_interval > 0)
    m.checkpoint_every = std::max<long long>(1, std::llround(s.checkpoint_interval / m.dt));
  s.inserter_names.resize(s.inserters.size());
  for (std::size_t k = 0; k < s.inserters.size(); ++k)
    if (s.inserter_names[k].empty()) s.inserter_names[k] = "inserter" + std::to_string(k);
  s.observer_names.resize(s.observers.size());
  for (std::size_t k = 0; k < s.observers.size(); ++k)
    if (s.observer_names[k].empty()) s.observer_names[k] = "observer" + std::to_string(k);
  m.scratch.resize(static_cast<std::size_t>(std::max(1, m.threads)));
  m.thread_m2.assign(m.scratch.size(), 0.0);
  m.thread_cpp.assign(m.scratch.size(), 0);
  m.thread_cpw.assign(m.scratch.size(), 0);
  m.body_seconds.assign(m.scratch.size(), 0.0);
  for (auto& sc : m.scratch) {
    sc.in.resize(contact_blocks(static_cast<std::size_t>(m.chunk)));
    sc.out.resize(contact_blocks(static_cast<std::size_t>(m.chunk)));
    sc.slot.resize(static_cast<std::size_t>(m.chunk));
    sc.hist.resize(static_cast<std::size_t>(m.chunk) * static_cast<std::size_t>(m.H));
  }
  m.rng.seed(s.seed);
  m.fill_view();
  m.view.contacts = [&m] { return m.contact_records(); };  // Impl stays where it is on the heap for the Simulation's life
}

Simulation::~Simulation() = default;

const SimView& Simulation::view() const {
  p_->fill_view();
  return p_->view;
}

std::vector<Index> Simulation::classes_of(const std::string& generator) const {
  std::vector<Index> out;
  for (std::size_t k = 0; k < p_->s.shapes.size(); ++k)
    if (p_->s.shapes[k].generator == generator) out.push_back(static_cast<Index>(k));
  return out;
}

Index Simulation::add_body(Index shape, const Vec3& x, const Quat& q, const Vec3& v) {
  Impl& m = *p_;
  if (shape < 0 || static_cast<std::size_t>(shape) >= m.s.shapes.size())
    throw std::out_of_range("add_body: unknown shape class");
  const ShapeLibraryEntry& e = m.s.shapes[static_cast<std::size_t>(shape)];
  auto& b = m.st.bodies;
  auto& sp = m.st.spheres;
  const Index id = static_cast<Index>(b.size());
  const Quat qn = q.normalized();
  b.x.push_back(x);
  b.v.push_back(v);
  b.q.push_back(qn);
  b.L.push_back(Vec3::Zero());
  b.omega.push_back(Vec3::Zero());
  b.force.push_back(Vec3::Zero());
  b.torque.push_back(Vec3::Zero());
  b.mass.push_back(e.mass);
  b.inertia.push_back(e.inertia);
  b.shape.push_back(shape);
  b.first_sphere.push_back(static_cast<Index>(sp.size()));
  b.n_spheres.push_back(static_cast<Index>(e.shape.radii.size()));
  b.id.push_back(id);
  const Mat3 R = qn.toRotationMatrix();
  for (std::size_t k = 0; k < e.shape.radii.size(); ++k) {
    sp.x.push_back(x + R * e.shape.offsets[k]);
    sp.offset.push_back(e.shape.offsets[k]);
    sp.radius.push_back(e.shape.radii[k]);
    sp.body.push_back(id);
    sp.material.push_back(e.material);
    m.lone.push_back(e.shape.radii.size() == 1 && e.shape.offsets[k].isZero(0) ? 1 : 0);
    if (m.ins_hash_n + 1 == sp.size() && m.ins_hash_step == m.step) {
      m.ins_hash[m.hash_key(sp.x.back())].push_back(static_cast<Index>(sp.size() - 1));
      m.ins_hash_n = sp.size();
    }
  }
  const std::size_t n = sp.size();
  m.x_build.resize(n, Vec3::Zero());
  m.ccount.resize(n, 0);
  m.need_rebuild = true;
  m.forces_valid = false;
  return id;
}

void Simulation::set_spin(Index body, const Vec3& omega) {
  auto& b = p_->st.bodies;
  if (body < 0 || static_cast<std::size_t>(body) >= b.size()) throw std::out_of_range("set_spin: unknown body");
  const auto k = static_cast<std::size_t>(body);
  b.L[k] = body_angular_momentum(b.q[k], b.inertia[k], omega);
  b.omega[k] = body_omega(b.q[k], b.inertia[k], b.L[k]);
  p_->forces_valid = false;
}

bool Simulation::is_free(Index shape, const Vec3& x, const Quat& q) const {
  Impl& m = *p_;
  const ShapeLibraryEntry& e = m.s.shapes.at(static_cast<std::size_t>(shape));
  m.refresh_ins_hash();
  const Mat3 R = q.normalized().toRotationMatrix();
  const auto& sp = m.st.spheres;
  for (std::size_t k = 0; k < e.shape.radii.size(); ++k) {
    const Vec3 c = x + R * e.shape.offsets[k];
    const Real r = e.shape.radii[k];
    for (const Wall* w : m.wall_ptrs)
      if (w->clearance(c) < r) return false;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = m.ins_hash.find(m.hash_key(c + m.ins_cell * Vec3(dx, dy, dz)));
          if (it == m.ins_hash.end()) continue;
          for (Index j : it->second) {
            const Real rr = r + sp.radius[static_cast<std::size_t>(j)];
            if ((sp.x[static_cast<std::size_t>(j)] - c).squaredNorm() < rr * rr) return false;
          }
        }
  }
  return true;
}

long long Simulation::Impl::quiet_steps(long long n) const {
  // The first step may follow anything; from the second on, none may need something serial before it (an active
  // inserter), and the health check may follow the last one only.
  n = std::min(n, steps_to_multiple(s.checks.every));  // the step after which the health check runs ends the run
  long long q = 1;
  Real t = time;
  while (q < n) {
    t += dt;  // the time at the start of step q + 1, added up as the steps add it
    bool inserting = false;
    for (const auto& ins : s.inserters) inserting = inserting || ins->active(t);
    if (inserting) break;
    ++q;
  }
  return q;
}

void Simulation::Impl::take_steps(Simulation& self, long long n) {
  for (auto& ins : s.inserters)
    if (ins->active(time)) ins->insert(self, rng, time);
  if (second_order && !forces_valid) {
    update_spheres();
    compute_forces(time);
  }
  advance(n);
  for (auto& w : s.walls) w->set_time(time);
  forces_valid = second_order;
  maybe_check(false);
}

void Simulation::step() { steps(1); }

void Simulation::steps(long long n) {
  Impl& m = *p_;
  while (n > 0) {
    const long long q = m.quiet_steps(n);
    m.take_steps(*this, q);
    n -= q;
  }
}

void Simulation::rebuild_neighbours() {
  Impl& m = *p_;
  m.update_spheres();
  m.rebuild();
}

void Simulation::insert_initial() {
  Impl& m = *p_;
  if (m.phase >= 2) return;  // restored from a checkpoint taken after settling
  if (m.phase == 0) {
    m.settle_e = 0;
    Real settle_t = 0;
    for (auto& ins : m.s.inserters) {
      ins->insert(*this, m.rng, m.time);
      m.settle_e = std::max(m.settle_e, ins->settle_energy_per_body());
      settle_t = std::max(settle_t, ins->max_settle_time());
    }
    if (m.s.log && !pouring()) m.s.log->info("inserted {} bodies ({} spheres)", m.st.bodies.size(), m.st.spheres.size());
    m.settle_t_end = m.time + (settle_t > 0 ? settle_t : std::numeric_limits<Real>::infinity());
    m.settle_k = 0;
    m.phase = 1;
    m.define_domain();
  }
  // settle_e: > 0 settle until the kinetic energy per body is below it (or the time limit); 0 no settling;
  // < 0 settle for a fixed time (a warm start from a bed: start_from_bed)
  if (m.settle_e == 0 || m.st.bodies.size() == 0) {
    m.phase = 2;
    return;
  }
  const long long check = std::max<long long>(1, static_cast<long long>(1e-3 / m.dt));
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_report = wall0;
  const long long step0 = m.step;
  for (;;) {
    // up to the next energy check, checkpoint or the time limit, whichever comes first (steps() runs them in one
    // parallel region where nothing else is due)
    long long q = check - m.settle_k % check;
    q = std::min(q, m.steps_to_checkpoint());
    {
      Real t = m.time;
      long long j = 0;
      while (j < q) {
        t += m.dt;
        ++j;
        if (t >= m.settle_t_end) break;
      }
      q = j;
    }
    steps(q);
    m.settle_k += q;
    if (m.s.log) {  // progress of a long pour and settling, as run() reports its own
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_report).count() >= m.s.progress_interval_s) {
        last_report = now;
        const double el = std::chrono::duration<double>(now - wall0).count();
        const double rate = el > 0 ? static_cast<double>(m.step - step0) / el : 0;
        const bool limit = std::isfinite(m.settle_t_end);
        m.s.log->info("{}: t = {:.3f}{} s, {} bodies, {:.0f} steps/s, {} contacts{}", pouring() ? "pouring" : "settling",
                      m.time, limit ? fmt::format(" / {:.3f}", m.settle_t_end) : std::string(), m.st.bodies.size(),
                      rate, m.n_pp + m.n_pw,
                      limit && rate > 0 ? fmt::format(", at most {:.0f} s left", (m.settle_t_end - m.time) / m.dt / rate)
                                        : std::string());
      }
    }
    if (m.settle_k % check == 0) {
      const Energies e = energies();
      if (e.total() / static_cast<Real>(m.st.bodies.size()) < m.settle_e) break;
    }
    if (m.time >= m.settle_t_end) {
      if (m.s.log && m.settle_e > 0)
        m.s.log->warn("settling stopped at max_settle_time (t = {:.3g} s) before reaching {:.3g} J per body", m.time,
                      m.settle_e);
      break;
    }
    m.maybe_checkpoint(*this);
  }
  m.phase = 2;
  if (m.s.log) m.s.log->info("settled after {} steps, t = {:.4g} s", m.settle_k, m.time);
}

bool Simulation::Impl::observers_done() const {
  bool any_done = false;
  for (const auto& o : s.observers) {
    const Observer::RunNeed need = o->run_need();
    if (need == Observer::RunNeed::more) return false;
    any_done = any_done || need == Observer::RunNeed::done;
  }
  return any_done;
}

void Simulation::run() {
  Impl& m = *p_;
  if (m.phase < 2) {  // no inserter ran: the bodies were added directly (tests, benchmarks)
    m.phase = 2;
    m.define_domain();
  }
  if (m.phase == 2 || m.phase == 4) {  // a fresh run; a restored one (phase 3) continues without on_start
    m.run_start_step = m.step;
    m.run_steps = static_cast<long long>(std::llround(m.s.duration / m.dt));
    for (auto& o : m.s.observers) o->on_start(view());
    m.phase = 3;
    if (m.s.stop_when_observed && m.s.log &&
        std::none_of(m.s.observers.begin(), m.s.observers.end(),
                     [](const auto& o) { return o->run_need() != Observer::RunNeed::none; }))
      m.s.log->warn("duration = auto, but no observer decides when the run ends (an aor observer does): running "
                    "max_duration = {:g} s", m.s.duration);
  }
  const long long n_steps = m.run_steps;
  const Real t_end = m.time + static_cast<Real>(m.run_start_step + n_steps - m.step) * m.dt;
  std::vector<long long> every;
  for (auto& o : m.s.observers) every.push_back(o->every(m.dt));
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  const long long start_step = m.step;
  for (long long k = m.step - m.run_start_step; k < n_steps; ++k) {
    // up to the next observer step, checkpoint or progress report (every 64 steps), in one call: steps() runs them
    // in one parallel region where nothing else is due; k is the last of them
    long long n = std::min(n_steps - k, 64 - (k & 63));
    for (long long e : every) n = std::min(n, m.steps_to_multiple(e));
    n = std::min(n, m.steps_to_checkpoint());
    steps(n);
    k += n - 1;
    bool observed = false;
    for (std::size_t q = 0; q < m.s.observers.size(); ++q)
      if (every[q] > 0 && m.step % every[q] == 0) {
        m.s.observers[q]->on_step(view());
        observed = true;
      }
    if (observed && m.s.stop_when_observed && m.observers_done()) {
      if (m.s.log)
        m.s.log->info("duration = auto: every measurement is taken at t = {:.4f} s; the run ends here ({:.3g} s "
                      "before its maximum)", m.time, static_cast<Real>(n_steps - k - 1) * m.dt);
      m.run_steps = k + 1;  // a checkpoint or restart after this point sees the run as complete
      break;
    }
    if (k + 1 < n_steps) m.maybe_checkpoint(*this);
    if ((k & 63) == 63 || k + 1 == n_steps) {
      const auto now = std::chrono::steady_clock::now();
      const double since = std::chrono::duration<double>(now - last).count();
      if (since >= m.s.progress_interval_s || k + 1 == n_steps) {
        last = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        Progress pr;
        pr.time = m.time;
        pr.end_time = t_end;
        pr.step = m.step;
        pr.steps_per_s = el > 0 ? static_cast<double>(m.step - start_step) / el : 0;
        pr.eta_s = pr.steps_per_s > 0 ? static_cast<double>(n_steps - k - 1) / pr.steps_per_s : 0;
        pr.n_contacts = m.n_pp + m.n_pw;
        if (m.s.log && m.s.log->should_log(spdlog::level::debug))
          m.s.log->debug("neighbour search: {} rebuilds so far ({:.0f} steps each on average), skin {:.3g} m, cell "
                         "{:.3g} m; {} sphere-sphere and {} sphere-wall contacts",
                         m.n_rebuilds, static_cast<double>(m.step) / static_cast<double>(std::max(1LL, m.n_rebuilds)),
                         m.skin, m.cell, m.n_pp, m.n_pw);
        if (m.s.progress) m.s.progress(pr);
        else if (m.s.log)
          m.s.log->info("t = {:.4f} / {:.4f} s, step {}, {:.0f} steps/s, {} contacts, ETA {:.0f} s", pr.time,
                        pr.end_time, pr.step, pr.steps_per_s, pr.n_contacts, pr.eta_s);
      }
    }
  }
  // The health check once more at the end, before any observer writes its result: the periodic check may lie up to
  // `checks.every` steps back, and a run that blew up since must not report what it measured on the wreck.
  m.maybe_check(true);
  for (auto& o : m.s.observers) o->on_finish(view());
  m.phase = 4;
}

bool Simulation::pouring() const {
  for (const auto& ins : p_->s.inserters)
    if (ins->active(p_->time)) return true;
  return false;
}

std::map<std::string, Real> Simulation::results() const {
  std::map<std::string, Real> r;
  for (std::size_t k = 0; k < p_->s.observers.size(); ++k)
    for (const auto& [key, v] : p_->s.observers[k]->results()) r[p_->s.observer_names[k] + "." + key] = v;
  return r;
}

std::vector<std::string> Simulation::failures() const {
  std::vector<std::string> f;
  for (std::size_t k = 0; k < p_->s.observers.size(); ++k) {
    const std::string msg = p_->s.observers[k]->failure();
    if (!msg.empty()) f.push_back(p_->s.observer_names[k] + ": " + msg);
  }
  return f;
}

const ParticleState& Simulation::state() const { return p_->st; }

void Simulation::set_body_velocity(Index body, const Vec3& v, const Vec3& omega) {
  auto& b = p_->st.bodies;
  const std::size_t k = static_cast<std::size_t>(body);
  b.v.at(k) = v;
  b.L[k] = body_angular_momentum(b.q[k], b.inertia[k], omega);
  b.omega[k] = body_omega(b.q[k], b.inertia[k], b.L[k]);
  p_->forces_valid = false;
}

Real Simulation::time() const { return p_->time; }
int Simulation::threads() const { return p_->threads; }
long long Simulation::step_count() const { return p_->step; }
Real Simulation::dt() const { return p_->dt; }
Real Simulation::rayleigh_time() const { return p_->t_rayleigh; }
Real Simulation::skin() const { return p_->skin; }

Energies Simulation::energies() const {
  p_->fill_view();
  return Energies{p_->view.kinetic_energy, p_->view.rotational_energy, p_->view.elastic_energy};
}

long long Simulation::n_contacts() const { return p_->n_pp; }
long long Simulation::n_wall_contacts() const { return p_->n_pw; }
long long Simulation::n_neighbour_pairs() const { return static_cast<long long>(p_->pi.size()); }
long long Simulation::n_rebuilds() const { return p_->n_rebuilds; }
const std::vector<int>& Simulation::contact_count() const { return p_->ccount; }
const std::vector<ShapeLibraryEntry>& Simulation::shapes() const { return p_->s.shapes; }
const MaterialTable& Simulation::materials() const { return p_->s.materials; }
const std::vector<const Wall*>& Simulation::walls() const { return p_->wall_ptrs; }

std::vector<ContactRecord> Simulation::contacts() const { return p_->contact_records(); }

std::vector<ContactRecord> Simulation::Impl::contact_records() const {
  const Impl& m = *this;
  std::vector<ContactRecord> out;
  const std::size_t h = static_cast<std::size_t>(m.H);
  const auto& sp = m.st.spheres;
  for (std::size_t k = 0; k < m.nslots() && k < m.touch.size(); ++k) {
    if (m.touch[k] != 1) continue;
    ContactRecord r;
    if (k < m.P()) {
      r.i = m.pi[k];
      r.j = m.pj[k];
      const Vec3 d = sp.x[static_cast<std::size_t>(r.i)] - sp.x[static_cast<std::size_t>(r.j)];
      r.normal = d.normalized();
      r.overlap = sp.radius[static_cast<std::size_t>(r.i)] + sp.radius[static_cast<std::size_t>(r.j)] - d.norm();
    } else {
      const std::size_t w = k - m.P();
      r.i = m.wc[w].sphere;
      r.feature = m.wc[w].feature;
      std::size_t wi = 0;
      while (w >= m.wall_begin[wi + 1]) ++wi;
      r.wall = static_cast<Index>(wi);
      r.normal = m.wg[w].n;
      r.overlap = m.wg[w].overlap;
    }
    r.force = m.out_of(k).f;
    r.torque_i = m.out_of(k).ti;
    r.torque_j = m.out_of(k).tj;
    r.history.resize(h);
    m.history_into(k, r.history.data());
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace granum
