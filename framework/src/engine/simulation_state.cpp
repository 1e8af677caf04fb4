// Checkpoint state of the engine: what Simulation::save_state writes and load_state reads back, in one order. The
// neighbour/contact lists are saved as they are (not rebuilt on load) because their order fixes the order of every
// force sum: a rebuilt list with the same pairs in another order would change the last bits of the result.
#include <fmt/format.h>

#include <random>
#include <sstream>

#include "simulation_impl.hpp"

namespace granum {

namespace {

// Writes/reads one plugin's state as a nested blob under its name, so that a plugin whose reader consumes too
// little or too much is named instead of shifting everything after it.
template <class T>
void save_plugins(ByteWriter& w, const std::vector<Owned<T>>& objs, const std::vector<std::string>& names) {
  w.put<std::uint64_t>(objs.size());
  for (std::size_t k = 0; k < objs.size(); ++k) {
    ByteWriter inner;
    objs[k]->save_state(inner);
    w.put(names[k]);
    w.put(inner.bytes());
  }
}

template <class T>
void load_plugins(ByteReader& r, std::vector<Owned<T>>& objs, const std::vector<std::string>& names,
                  const char* what, const SimView& view) {
  const auto n = r.get<std::uint64_t>();
  if (n != objs.size())
    throw CheckpointError(fmt::format("checkpoint has {} {}s, the scenario {}", n, what, objs.size()));
  for (std::size_t k = 0; k < objs.size(); ++k) {
    std::string name, blob;
    r.get(name);
    r.get(blob);
    if (name != names[k])
      throw CheckpointError(fmt::format("checkpoint {} {} is '{}', the scenario's is '{}'", what, k, name, names[k]));
    ByteReader inner(blob);
    try {
      objs[k]->load_state(inner, view);
    } catch (const CheckpointError& e) {
      throw CheckpointError(fmt::format("{} '{}': {}", what, name, e.what()));
    }
    if (!inner.at_end())
      throw CheckpointError(fmt::format("{} '{}' read {} bytes less than it saved: its state layout changed", what,
                                        name, inner.remaining()));
  }
}

void require(bool ok, const char* what) {
  if (!ok) throw CheckpointError(std::string("checkpoint state is inconsistent: ") + what);
}

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

template <class T>
std::uint64_t fnv1a(std::uint64_t h, const std::vector<T>& v) {
  return fnv1a(h, v.data(), v.size() * sizeof(T));
}

}  // namespace

void Simulation::save_state(ByteWriter& w) const {
  const Impl& m = *p_;
  w.section("engine");
  w.put(m.step);
  w.put(m.time);
  w.put(m.dt);
  w.put(m.phase);
  w.put(m.settle_k);
  w.put(m.settle_e);
  w.put(m.settle_t_end);
  w.put(m.run_start_step);
  w.put(m.run_steps);
  w.put(m.need_rebuild);
  w.put(m.forces_valid);
  w.put(m.n_rebuilds);
  w.put(m.n_pp);
  w.put(m.n_pw);
  w.put(m.domain_lo);
  w.put(m.domain_hi);
  w.put(m.ke_last);
  w.put(m.ke_last_step);
  w.put(m.elastic_energy);
  w.put<std::uint64_t>(m.s.shapes.size());
  w.put<std::int32_t>(m.H);
  const auto& b = m.st.bodies;
  w.section("bodies");
  b.for_each_array([&](const auto& a) { w.put(a); });
  w.put(m.n_reorders);
  const auto& sp = m.st.spheres;
  w.section("spheres");
  sp.for_each_array([&](const auto& a) { w.put(a); });
  w.put(m.lone);
  w.put(m.ccount);
  w.put(m.x_build);
  w.section("contacts");
  w.put(m.pi);
  w.put(m.pj);
  w.put(m.wc);
  w.put(m.wall_begin);
  {  // the history per slot (zero where none is stored), as the checkpoint format has it
    const std::size_t h = static_cast<std::size_t>(m.H);
    std::vector<Real> hist(m.touch.size() * h);
    for (std::size_t k = 0; k < m.touch.size(); ++k) m.history_into(k, hist.data() + k * h);
    w.put(hist);
  }
  w.put(m.touch);
  {  // outputs of the touching contacts, in slot order
    std::vector<Vec3> f, ti, tj;
    for (std::size_t k = 0; k < m.touch.size(); ++k)
      if (m.touch[k] == 1) {
        f.push_back(m.out_of(k).f);
        ti.push_back(m.out_of(k).ti);
        tj.push_back(m.out_of(k).tj);
      }
    w.put(f);
    w.put(ti);
    w.put(tj);
  }
  w.put(m.wall_travel);
  w.section("rng");
  std::ostringstream rs;
  rs << m.rng;
  w.put(rs.str());
  w.section("inserters");
  save_plugins(w, m.s.inserters, m.s.inserter_names);
  w.section("observers");
  save_plugins(w, m.s.observers, m.s.observer_names);
  w.section("end");
}

// The engine section, the bodies and the spheres: what load_state and parse_bed both read, in save_state's order.
void Simulation::Impl::read_bodies_part(ByteReader& r, Real& saved_dt, std::uint64_t& saved_shapes,
                                        std::int32_t& saved_history) {
  Impl& m = *this;
  r.section("engine");
  r.get(m.step);
  r.get(m.time);
  saved_dt = r.get<Real>();
  r.get(m.phase);
  require(m.phase >= 0 && m.phase <= 4, "run phase");
  r.get(m.settle_k);
  r.get(m.settle_e);
  r.get(m.settle_t_end);
  r.get(m.run_start_step);
  r.get(m.run_steps);
  r.get(m.need_rebuild);
  r.get(m.forces_valid);
  r.get(m.n_rebuilds);
  r.get(m.n_pp);
  r.get(m.n_pw);
  r.get(m.domain_lo);
  r.get(m.domain_hi);
  r.get(m.ke_last);
  r.get(m.ke_last_step);
  r.get(m.elastic_energy);
  saved_shapes = r.get<std::uint64_t>();
  saved_history = r.get<std::int32_t>();
  auto& b = m.st.bodies;
  r.section("bodies");
  b.for_each_array([&](auto& a) { r.get(a); });
  r.get(m.n_reorders);
  const std::size_t nb = b.x.size();
  b.for_each_array([&](const auto& a) { require(a.size() == nb, "body arrays"); });
  {  // the ids are a permutation of 0 .. nb - 1
    std::vector<std::uint8_t> seen(nb, 0);
    for (Index id : b.id) {
      require(id >= 0 && static_cast<std::size_t>(id) < nb && !seen[static_cast<std::size_t>(id)], "body ids");
      seen[static_cast<std::size_t>(id)] = 1;
    }
  }
  auto& sp = m.st.spheres;
  r.section("spheres");
  sp.for_each_array([&](auto& a) { r.get(a); });
  r.get(m.lone);
  r.get(m.ccount);
  r.get(m.x_build);
  const std::size_t ns = sp.x.size();
  sp.for_each_array([&](const auto& a) { require(a.size() == ns, "sphere arrays"); });
  require(m.lone.size() == ns && m.ccount.size() == ns && m.x_build.size() == ns, "sphere arrays");
  Index next = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    require(b.shape[k] >= 0 && static_cast<std::uint64_t>(b.shape[k]) < saved_shapes, "body shape class");
    require(b.first_sphere[k] == next && b.n_spheres[k] > 0, "body sphere ranges");
    next += b.n_spheres[k];
  }
  require(static_cast<std::size_t>(next) == ns, "body sphere ranges");
}

void Simulation::load_state(ByteReader& r) {
  Impl& m = *p_;
  Real dt = 0;
  std::uint64_t n_shapes = 0;
  std::int32_t history = 0;
  m.read_bodies_part(r, dt, n_shapes, history);
  if (dt != m.dt)
    throw CheckpointError(fmt::format("checkpoint time step {:.17g} s differs from the scenario's {:.17g} s", dt, m.dt));
  if (n_shapes != m.s.shapes.size())
    throw CheckpointError("checkpoint was written for a scenario with a different number of shape classes");
  if (history != m.H)
    throw CheckpointError("checkpoint was written with a contact model keeping a different amount of history");
  const auto& b = m.st.bodies;
  const auto& sp = m.st.spheres;
  const std::size_t nb = b.x.size(), ns = sp.x.size();
  for (std::size_t i = 0; i < ns; ++i)
    require(sp.body[i] >= 0 && static_cast<std::size_t>(sp.body[i]) < nb && sp.material[i] >= 0 &&
                sp.material[i] < m.nm,
            "sphere body/material ids");
  r.section("contacts");
  r.get(m.pi);
  r.get(m.pj);
  r.get(m.wc);
  r.get(m.wall_begin);
  std::vector<Real> hist;
  r.get(hist);
  r.get(m.touch);
  std::vector<Vec3> out_f, out_ti, out_tj;
  r.get(out_f);
  r.get(out_ti);
  r.get(out_tj);
  r.get(m.wall_travel);
  const std::size_t nsl = m.pi.size() + m.wc.size();
  require(m.pj.size() == m.pi.size(), "pair list");
  for (std::size_t k = 0; k < m.pi.size(); ++k)
    require(m.pi[k] >= 0 && m.pj[k] >= 0 && static_cast<std::size_t>(m.pi[k]) < ns &&
                static_cast<std::size_t>(m.pj[k]) < ns,
            "pair list sphere ids");
  for (const auto& c : m.wc) require(c.sphere >= 0 && static_cast<std::size_t>(c.sphere) < ns, "wall candidates");
  require(m.wall_begin.size() == m.wall_ptrs.size() + 1 || (m.wall_begin.empty() && m.wc.empty()), "wall groups");
  if (!m.wall_begin.empty()) {
    require(m.wall_begin.front() == 0 && m.wall_begin.back() == m.wc.size(), "wall groups");
    for (std::size_t w = 0; w + 1 < m.wall_begin.size(); ++w) require(m.wall_begin[w] <= m.wall_begin[w + 1], "wall groups");
  }
  require(hist.size() == nsl * static_cast<std::size_t>(m.H) && m.touch.size() == nsl, "contact slots");
  {
    const auto touching = static_cast<std::size_t>(std::count(m.touch.begin(), m.touch.end(), std::uint8_t{1}));
    require(out_f.size() == touching && out_ti.size() == touching && out_tj.size() == touching, "contact outputs");
    // back into the compact layouts: outputs of the touching slots, history of every slot that may have one
    // (touching, or carried over by a rebuild), each chunk's in slot order. A chunk holds either kind, never both
    // (a force pass evaluates every slot; a rebuild marks them all): the same index then serves both arrays.
    const std::size_t h = static_cast<std::size_t>(m.H), nch = (nsl >> m.chunk_shift) + 1;
    m.chunk_out.assign(nch, {});
    m.chunk_hist.assign(nch, {});
    m.oidx.assign(nsl, -1);
    std::size_t q = 0;
    for (std::size_t k = 0; k < nsl; ++k) {
      if (m.touch[k] == 0) continue;
      require(m.touch[k] <= 2, "contact state");
      auto& ch = m.chunk_hist[k >> m.chunk_shift];
      auto& co = m.chunk_out[k >> m.chunk_shift];
      const std::size_t at = h ? ch.size() / h : (m.touch[k] == 1 ? co.size() : 0);
      m.oidx[k] = static_cast<std::int32_t>(at);
      if (h) ch.insert(ch.end(), hist.begin() + static_cast<std::ptrdiff_t>(k * h), hist.begin() + static_cast<std::ptrdiff_t>((k + 1) * h));
      if (m.touch[k] == 1) {
        require(co.size() == at, "contact state (a chunk mixes evaluated and rebuilt slots)");
        co.push_back({out_f[q], out_ti[q], out_tj[q], k < m.P() ? m.pi[k] : m.wc[k - m.P()].sphere,
                      k < m.P() ? m.pj[k] : Index{-1}});
        ++q;
      }
    }
  }
  require(m.wall_travel.size() == m.wall_ptrs.size(), "walls");
  r.section("rng");
  std::string rs;
  r.get(rs);
  std::istringstream ri(rs);
  ri >> m.rng;
  if (!ri) throw CheckpointError("checkpoint random-number state is unreadable");
  // derived data: the wall geometry scratch, the walls' pose, the insertion hash
  m.wg.assign(m.wc.size(), WallContactGeom{});
  for (auto& wall : m.s.walls) wall->set_time(m.time);
  m.ins_hash.clear();
  m.ins_hash_step = -1;
  m.ins_hash_n = 0;
  m.disp_valid = false;
  m.force_pass_ready = false;
  m.fill_view();
  r.section("inserters");
  load_plugins(r, m.s.inserters, m.s.inserter_names, "inserter", m.view);
  r.section("observers");
  load_plugins(r, m.s.observers, m.s.observer_names, "observer", m.view);
  r.section("end");
  if (!r.at_end()) throw CheckpointError("checkpoint has trailing bytes after its state");
}

Bed Simulation::parse_bed(std::string_view state) {
  ByteReader r(state);
  Impl m;  // scratch: only the bodies' part of the state is read into it
  Real dt = 0;
  std::uint64_t n_shapes = 0;
  std::int32_t history = 0;
  m.read_bodies_part(r, dt, n_shapes, history);
  require(m.phase >= 1, "the saved run had inserted nothing yet");
  Bed bed;
  bed.step = m.step;
  bed.time = m.time;
  bed.phase = m.phase;
  bed.shape_classes = static_cast<std::size_t>(n_shapes);
  // Bodies in id order: the order they were added in, whatever renumbering the saved run did since.
  const auto& b = m.st.bodies;
  const std::size_t nb = b.x.size();
  std::vector<std::size_t> by_id(nb);
  for (std::size_t k = 0; k < nb; ++k) by_id[static_cast<std::size_t>(b.id[k])] = k;
  for (std::size_t id = 0; id < nb; ++id) {
    const std::size_t k = by_id[id];
    bed.shape.push_back(b.shape[k]);
    bed.x.push_back(b.x[k]);
    bed.q.push_back(b.q[k]);
    bed.v.push_back(b.v[k]);
    bed.L.push_back(b.L[k]);
    bed.omega.push_back(b.omega[k]);
    for (Index s = 0; s < b.n_spheres[k]; ++s)
      bed.sphere_radius.push_back(m.st.spheres.radius[static_cast<std::size_t>(b.first_sphere[k] + s)]);
  }
  return bed;
}

void Simulation::start_from_bed(const Bed& bed, Real settle_time, Real perturb_speed) {
  Impl& m = *p_;
  if (m.phase != 0 || m.st.bodies.size() != 0)
    throw CheckpointError("a bed can only start a simulation that holds no bodies yet");
  if (const std::string why = bed_shape_mismatch(bed, m.s.shapes); !why.empty()) throw CheckpointError(why);
  for (std::size_t k = 0; k < bed.bodies(); ++k) {
    add_body(bed.shape[k], bed.x[k], bed.q[k], bed.v[k]);
    auto& bb = m.st.bodies;
    bb.q[k] = bed.q[k];  // as saved (add_body normalises: the same to rounding, but keep the bits)
    bb.L[k] = bed.L[k];
    bb.omega[k] = bed.omega[k];
  }
  if (perturb_speed > 0) {  // a direction uniform on the sphere per body, in body order, from the scenario's seed
    std::normal_distribution<Real> n01(0, 1);
    auto& bb = m.st.bodies;
    for (std::size_t k = 0; k < bb.size(); ++k) {
      Vec3 d(n01(m.rng), n01(m.rng), n01(m.rng));
      if (d.norm() > 0) bb.v[k] += perturb_speed * d.normalized();
    }
  }
  m.update_spheres();
  m.step = bed.step;
  m.time = bed.time;
  for (auto& w : m.s.walls) w->set_time(m.time);
  m.s.inserters.clear();
  m.s.inserter_names.clear();
  m.define_domain();
  // settle by time only: a negative energy target is never reached (insert_initial)
  m.settle_e = settle_time > 0 ? Real(-1) : Real(0);
  m.settle_t_end = m.time + settle_time;
  m.settle_k = 0;
  m.phase = 1;
  m.need_rebuild = true;
  m.forces_valid = false;
  m.fill_view();
}

std::map<std::string, std::size_t> Simulation::memory_bytes() const {
  const Impl& m = *p_;
  auto cap = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  const auto& b = m.st.bodies;
  const auto& sp = m.st.spheres;
  std::map<std::string, std::size_t> out;
  out["bodies"] = cap(b.x) + cap(b.v) + cap(b.q) + cap(b.L) + cap(b.omega) + cap(b.force) + cap(b.torque) +
                  cap(b.mass) + cap(b.inertia) + cap(b.shape) + cap(b.first_sphere) + cap(b.n_spheres);
  out["spheres"] = cap(sp.x) + cap(sp.offset) + cap(sp.radius) + cap(sp.body) + cap(sp.material) + cap(m.lone);
  out["sphere_scratch"] = cap(m.x_build) + cap(m.ccount);
  out["cells"] = cap(m.cell_start) + cap(m.cell_items) + cap(m.sphere_cell);
  out["pairs"] = cap(m.pi) + cap(m.pj) + cap(m.wc) + cap(m.wg) + cap(m.touch) + cap(m.oidx);
  std::size_t hi = cap(m.chunk_hist);
  for (const auto& c : m.chunk_hist) hi += cap(c);
  out["history"] = hi;
  std::size_t co = cap(m.chunk_out);
  for (const auto& c : m.chunk_out) co += cap(c);
  out["contact_outputs"] = co;
  std::size_t sc = 0;
  for (const auto& s : m.scratch) sc += cap(s.in) + cap(s.out) + cap(s.hist) + cap(s.slot);
  out["batch_scratch"] = sc;
  return out;
}

std::uint64_t Simulation::state_digest() const {
  const Impl& m = *p_;
  const auto& b = m.st.bodies;
  std::uint64_t h = 14695981039346656037ull;
  h = fnv1a(h, &m.step, sizeof m.step);
  h = fnv1a(h, &m.time, sizeof m.time);
  h = fnv1a(h, b.id);
  h = fnv1a(h, b.x);
  h = fnv1a(h, b.q);
  h = fnv1a(h, b.v);
  h = fnv1a(h, b.L);
  return h;
}

}  // namespace granum
