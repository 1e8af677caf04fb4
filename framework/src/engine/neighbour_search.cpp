// The neighbour search of the engine core (Simulation::Impl): when to rebuild (the Verlet skin test), the cell
// binning, the optional reordering of bodies by cell, and the candidate pair lists (sphere-sphere in deterministic
// blocks, sphere-wall from each wall), merged with the contact history of the previous list. README.md in this
// folder gives the order of a step.
#include "simulation_impl.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "granum/diagnostics.hpp"
#include "granum/kernels/mixing.hpp"
#include "granum/kernels/rigid_rotation.hpp"

namespace granum {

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
  const Real search_margin = skin + reach;  // the Verlet skin, and the gap across which the contact model acts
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
            const Real cut = ri + c.r + search_margin;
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
    wall_ptrs[w]->find_candidates(sp, skin + reach, tmp);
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

}  // namespace granum
