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
  const ContactModelInfo info = s.contact->info();
  m.H = info.history_doubles;
  m.overwrite_outputs = info.overwrites_outputs;
  s.contact->prepare(s.materials, s.interactions);
  const Real r_large = std::max(m.r_max, rmin);
  m.ins_cell = 2.0 * r_large;
  m.reach = s.contact->reach(r_large);
  if (!(m.reach >= 0) || !std::isfinite(m.reach))
    throw ConfigError(SourceLocation{}, "contact",
                      fmt::format("the contact model's reach beyond touching is {} m; it must be finite and >= 0", m.reach));
  if (m.reach > 2.0 * r_large)
    throw ConfigError(SourceLocation{}, "contact",
                      fmt::format("the contact model acts across gaps up to {:.4g} m, more than the diameter of the "
                                  "largest sphere ({:.4g} m): check the cohesion parameters (a liquid bridge's "
                                  "volume, a JKR surface energy)",
                                  m.reach, 2.0 * r_large));
  m.cell = s.cell_size > 0 ? s.cell_size : 2.0 * r_large + m.skin + m.reach;
  if (s.log && m.reach > 0)
    s.log->info("contacts beyond touching: the contact model acts across gaps up to {:.4g} m ({:.3g} of the largest "
                "sphere's radius); the neighbour search and the walls reach that far",
                m.reach, m.reach / r_large);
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
    s.walls[w]->set_contact_reach(m.reach);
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
