// The force pass of the engine core (Simulation::Impl): wall geometry, the contact batches (gather, one model call
// per batch, scatter), the thread team and its chunks, and the deterministic reduction of contact forces onto the
// bodies. README.md in this folder gives the order of a step.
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
    const Real rs = sp.radius[i] + sp.radius[j] + reach;  // reach 0: touching; > 0: also across a gap below it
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
  batch.beyond_touch = reach > 0;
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

}  // namespace granum
