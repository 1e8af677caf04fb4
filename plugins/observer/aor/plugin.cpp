// observer/aor: the angle of repose as the paper measures it (granum/analysis/angle_of_repose.hpp, PHYSICS.md §9):
// the particles in a slab next to the chosen drum end wall (default the base = the material side; thickness default
// two widths of the widest seed), projected onto the cross-section, the free-surface profile digitised, its ends near
// the shell trimmed, a least-squares line fitted, AOR = atan |slope|. `samples` pictures `interval` apart from
// `start` seconds after the run begins (after insertion and settling) — the paper's four pictures — give each value,
// the mean, the standard deviation and the worst R². Writes aor.csv and aor_sample_K.svg (the cross-section with
// the particles, the profile points and the fitted line: the paper's Figs 3–4) into the run folder.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>

#include "drum_common.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/output/svg_picture.hpp"
#include "granum/plugin.hpp"

namespace {

using namespace granum;

struct Sample {
  Real time = 0;
  AorResult r;
  std::string picture;
};

class AorObserver final : public Observer {
 public:
  AorObserver(const ParamTable& p, const BuildContext& ctx) : name_(ctx.name), log_(ctx.log) {
    if (p.has("wall")) wall_ = p.string("wall");
    cover_ = p.string("side") == "cover";
    thickness_ = p.real("thickness");
    start_ = p.real("start");
    samples_ = static_cast<int>(p.integer("samples"));
    interval_ = p.real("interval");
    opt_.trim_fraction = p.real("trim_fraction");
    opt_.bin_width = p.real("bin_width");
    opt_.min_particles_per_bin = static_cast<std::size_t>(p.integer("min_particles_per_bin"));
    opt_.outlier_sigma = p.real("outlier_sigma");
    pictures_ = p.boolean("pictures");
    picture_px_ = static_cast<int>(p.integer("picture_size"));
    fail_invalid_ = p.boolean("fail_on_invalid");
  }

  long long every(Real dt) const override { return std::max<long long>(1, std::llround(0.005 / dt)); }

  void on_start(const SimView& v) override {
    t0_ = v.time;
    drum_ = drum::find(v, wall_);
    if (!drum_) {
      failure_ = wall_.empty() ? "no drum wall in the scenario" : "no wall called \"" + wall_ + "\"";
      return;
    }
  }

  void on_step(const SimView& v) override {
    if (!drum_) return;
    while (static_cast<int>(taken_.size()) < samples_ &&
           v.time + 0.5 * v.dt >= t0_ + start_ + interval_ * static_cast<Real>(taken_.size()))
      take(v);
  }

  void on_finish(const SimView& v) override {
    if (!drum_) return;
    if (taken_.empty()) {
      if (log_)
        log_->warn("observers.{}: the run ended ({:.3g} s) before the first sample at start = {:g} s; measuring once at "
                   "the end instead",
                   name_, v.time - t0_, start_);
      take(v);
    } else if (static_cast<int>(taken_.size()) < samples_ && log_) {
      log_->warn("observers.{}: only {} of {} samples fit into the run", name_, taken_.size(), samples_);
    }
    int valid = 0;
    Real sum = 0, sum2 = 0, r2min = 1;
    for (const auto& s : taken_)
      if (s.r.ok) {
        ++valid;
        sum += s.r.angle_deg;
        r2min = std::min(r2min, s.r.r_squared);
      }
    const Real mean = valid ? sum / valid : std::nan("");
    for (const auto& s : taken_)
      if (s.r.ok) sum2 += (s.r.angle_deg - mean) * (s.r.angle_deg - mean);
    res_["aor_mean_deg"] = mean;
    res_["aor_sd_deg"] = valid > 1 ? std::sqrt(sum2 / (valid - 1)) : (valid == 1 ? 0.0 : std::nan(""));
    res_["aor_r2_min"] = valid ? r2min : std::nan("");
    res_["samples"] = valid;
    for (std::size_t k = 0; k < taken_.size(); ++k)
      res_[fmt::format("aor_deg_{}", k + 1)] = taken_[k].r.ok ? taken_[k].r.angle_deg : std::nan("");
    if (fill_ >= 0) {
      res_["fill_level"] = fill_;
      res_["solid_fraction"] = solid_;
    }
    if (valid == 0 && fail_invalid_) failure_ = "no valid angle-of-repose sample";
    if (log_) {
      if (valid)
        log_->info("observers.{}: AOR = {:.2f} +- {:.2f} deg over {} samples (min R^2 {:.3f}); aor.csv and pictures in {}",
                   name_, mean, res_["aor_sd_deg"], valid, r2min, v.output_dir.empty() ? "(no output)" : v.output_dir.string());
      else
        log_->warn("observers.{}: no valid AOR sample ({})", name_, taken_.empty() ? "none taken" : taken_.back().r.message);
    }
  }

  std::map<std::string, Real> results() const override { return res_; }
  // The samples' numbers (their pictures are already on disk); the drum is looked up again.
  void save_state(ByteWriter& w) const override {
    w.put(t0_);
    w.put(fill_);
    w.put(solid_);
    w.put(failure_);
    w.put<std::uint64_t>(taken_.size());
    for (const auto& s : taken_) {
      w.put(s.time);
      w.put(s.r.ok);
      w.put(s.r.angle_deg);
      w.put(s.r.slope);
      w.put(s.r.intercept);
      w.put(s.r.r_squared);
      w.put<std::uint64_t>(s.r.points_used);
      w.put<std::uint64_t>(s.r.particles_in_slab);
      w.put(s.r.message);
      w.put(s.picture);
    }
  }
  void load_state(ByteReader& r, const SimView& v) override {
    r.get(t0_);
    r.get(fill_);
    r.get(solid_);
    r.get(failure_);
    taken_.resize(static_cast<std::size_t>(r.get<std::uint64_t>()));
    for (auto& s : taken_) {
      r.get(s.time);
      r.get(s.r.ok);
      r.get(s.r.angle_deg);
      r.get(s.r.slope);
      r.get(s.r.intercept);
      r.get(s.r.r_squared);
      s.r.points_used = static_cast<decltype(s.r.points_used)>(r.get<std::uint64_t>());
      s.r.particles_in_slab = static_cast<decltype(s.r.particles_in_slab)>(r.get<std::uint64_t>());
      r.get(s.r.message);
      r.get(s.picture);
    }
    drum_ = drum::find(v, wall_);
  }
  std::string failure() const override { return failure_; }

 private:
  void take(const SimView& v) {
    Sample s;
    s.time = v.time;
    const auto& sp = v.state->spheres;
    AorOptions o = opt_;
    const DrumFrame f = drum::analysis_frame(*drum_, v.gravity);
    const Real th = thickness_ > 0 ? thickness_ : 4 * drum::max_radius(v);
    o.slab_thickness = th;
    o.slab_start = cover_ ? f.length - th : 0;
    try {
      s.r = measure_angle_of_repose(sp.x, sp.radius, f, o);
    } catch (const std::exception& e) {
      s.r.ok = false;
      s.r.message = e.what();
    }
    const std::size_t k = taken_.size() + 1;
    if (fill_ < 0) {  // the bed at the first sample (after pouring/settling, in the steady state)
      const auto m = drum::bed_metrics(v, *drum_);
      if (m.ok) {
        fill_ = m.fill_level;
        solid_ = m.solid_fraction;
        if (log_)
          log_->info("observers.{}: bed: {} bodies fill {:.1f} % of the drum volume (bed-surface estimate), solid "
                     "fraction {:.3f}",
                     name_, m.bodies, 100 * m.fill_level, m.solid_fraction);
      }
    }
    if (!v.output_dir.empty() && pictures_) {
      DrumSection sec;
      for (const auto& d : s.r.slab) sec.particles.push_back({d.x, d.y, d.r});
      for (const auto& p : s.r.profile) sec.profile.push_back({p.x, p.y, p.used});
      sec.has_fit = s.r.ok;
      sec.slope = s.r.slope;
      sec.intercept = s.r.intercept;
      sec.fit_x_min = s.r.fit_x_min;
      sec.fit_x_max = s.r.fit_x_max;
      sec.angle_deg = s.r.angle_deg;
      sec.r_squared = s.r.r_squared;
      sec.message = s.r.message;
      DrumPictureOptions po;
      po.drum_radius = f.radius;
      po.size_px = picture_px_;
      po.title = fmt::format("{}: sample {}, t = {:.2f} s, slab {:.1f} mm at the {}", name_, k, v.time - t0_, th * 1e3,
                             cover_ ? "cover" : "base");
      s.picture = fmt::format("aor_sample_{}.svg", k);
      write_drum_section_svg(v.output_dir / s.picture, sec, po);
    }
    if (log_) {
      if (s.r.ok)
        log_->info("observers.{}: sample {} at t = {:.3f} s: AOR = {:.2f} deg (R^2 {:.3f}, {} profile points, {} "
                   "particles in the slab)",
                   name_, k, v.time - t0_, s.r.angle_deg, s.r.r_squared, s.r.points_used, s.r.particles_in_slab);
      else
        log_->warn("observers.{}: sample {} at t = {:.3f} s: no fit: {}", name_, k, v.time - t0_, s.r.message);
    }
    taken_.push_back(std::move(s));
    if (!v.output_dir.empty()) write_csv(v.output_dir);
  }

  void write_csv(const std::filesystem::path& dir) const {
    std::string t = "sample,time_s,run_time_s,ok,aor_deg,slope,intercept,r_squared,points_used,particles_in_slab,picture\n";
    for (std::size_t k = 0; k < taken_.size(); ++k) {
      const auto& s = taken_[k];
      t += fmt::format("{},{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{}\n", k + 1, s.time, s.time - t0_,
                       s.r.ok ? 1 : 0, s.r.ok ? s.r.angle_deg : std::nan(""), s.r.slope, s.r.intercept, s.r.r_squared,
                       s.r.points_used, s.r.particles_in_slab, s.picture);
    }
    write_file_atomically(dir / "aor.csv", t);
  }

  std::string name_;
  spdlog::logger* log_;
  std::string wall_;
  bool cover_ = false;
  Real thickness_ = 0, start_ = 0, interval_ = 1;
  int samples_ = 4;
  AorOptions opt_;
  bool pictures_ = true, fail_invalid_ = false;
  int picture_px_ = 800;
  Real t0_ = 0, fill_ = -1, solid_ = 0;
  const Wall* drum_ = nullptr;
  std::vector<Sample> taken_;
  std::map<std::string, Real> res_;
  std::string failure_;
};

std::unique_ptr<Observer> make(const ParamTable& p, const BuildContext& ctx) {
  return std::make_unique<AorObserver>(p, ctx);
}

void register_all(Registrar& r) {
  r.add_observer(
      "aor", &make,
      "Angle of repose as the paper measures it: slab next to the drum's base (material side), free-surface "
      "profile, ends trimmed, least-squares line; `samples` pictures after `start`; aor.csv + one SVG per sample",
      {
          ParamSpec::string("wall", "Drum wall (default: the first wall with a drum frame)").opt().names_a("walls"),
          ParamSpec::string("side", "End wall the slab lies against: base = the material plate, cover = the acrylic cover")
              .def("base").one_of({"base", "cover"}),
          ParamSpec::real("thickness", "m", "Slab thickness along the axis (0 = two widths of the widest particle = 4 r_max)")
              .non_negative().def(ParamValue(Real(0.0))),
          ParamSpec::real("start", "s", "First sample this long after the run starts (after insertion and settling): steady state")
              .non_negative().def(ParamValue(Real(2.0))),
          ParamSpec::integer("samples", "Number of samples (the paper: 4 pictures)").range(1, 10000).def(4),
          ParamSpec::real("interval", "s", "Time between samples").positive().def(ParamValue(Real(1.0))),
          ParamSpec::real("trim_fraction", "", "Fraction of the profile's extent discarded at each end (near the shell)")
              .range(0.0, 0.45).def(ParamValue(Real(0.2))),
          ParamSpec::real("bin_width", "m", "Profile sampling interval (0 = the mean sphere radius)").non_negative().def(ParamValue(Real(0.0))),
          ParamSpec::integer("min_particles_per_bin", "Bins covered by fewer slab particles are not the bed surface")
              .range(1, 1000).def(2),
          ParamSpec::real("outlier_sigma", "", "Refit without points beyond this many robust sigmas (0 = off)").non_negative().def(ParamValue(Real(3.5))),
          ParamSpec::boolean("pictures", "Write aor_sample_K.svg for each sample").def(ParamValue(true)),
          ParamSpec::integer("picture_size", "Picture width and height, px").range(100, 10000).def(800),
          ParamSpec::boolean("fail_on_invalid", "Fail the run (exit 3) when no sample gives a fit").def(ParamValue(false)),
      });
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_observer_aor", "0.1.0", "Angle of repose in the drum as the paper measures it")
