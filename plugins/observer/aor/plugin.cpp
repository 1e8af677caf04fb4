// observer/aor: the angle of repose as the paper measures it (granum/analysis/angle_of_repose.hpp, docs/physics.md §9.3):
// the particles in a slab next to the chosen drum end wall (default the base = the material side; thickness default
// two widths of the widest seed), projected onto the cross-section, the free-surface profile digitised, its ends near
// the shell trimmed, a least-squares line fitted, AOR = atan |slope|. `samples` pictures `interval` apart from
// `start` seconds after the run begins (after insertion and settling) — the paper's four pictures — give each value,
// the mean, the standard deviation and the worst R². Writes aor.csv and aor_sample_K.svg (the cross-section with
// the particles, the profile points and the fitted line: the paper's Figs 3–4) into the run folder.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "granum/plugin_helpers/drum_common.hpp"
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
    opt_.shell_band = p.real("shell_band");
    opt_.min_chord_fraction = p.real("min_chord_fraction");
    pictures_ = p.boolean("pictures");
    picture_px_ = static_cast<int>(p.integer("picture_size"));
    fail_invalid_ = p.boolean("fail_on_invalid");
    steady_ = p.boolean("steady");
    probe_dt_ = p.real("probe_interval");
    window_ = p.real("steady_window");
    tolerance_ = p.real("steady_tolerance");
    if (steady_ && window_ < 4 * probe_dt_ * (1 - 1e-9))
      p.fail("steady_window", fmt::format("the trend test needs at least five probes in its window: steady_window >= "
                                          "4 x probe_interval = {:g} s", 4 * probe_dt_));
  }

  RunNeed run_need() const override {
    return static_cast<int>(taken_.size()) < samples_ ? RunNeed::more : RunNeed::done;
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
    if (steady_) {
      probe(v);  // the series goes on after it became steady (aor_probes.csv)
      if (steady_at_ < 0) return;
    }
    const Real first = steady_ ? std::max(start_, steady_at_) : start_;
    while (static_cast<int>(taken_.size()) < samples_ &&
           v.time + 0.5 * v.dt >= t0_ + first + interval_ * static_cast<Real>(taken_.size()))
      take(v);
  }

  void on_finish(const SimView& v) override {
    if (!drum_) return;
    if (taken_.empty() && steady_ && steady_at_ < 0 && log_) {
      log_->warn("observers.{}: the AOR never became steady ({} probes; the last {:g} s changed by {:.2f} deg, more "
                 "than steady_tolerance = {:g} deg)",
                 name_, probes_.size(), window_, last_change_, tolerance_);
    }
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
    res_["samples_taken"] = static_cast<Real>(taken_.size());
    res_["samples_invalid"] = static_cast<Real>(static_cast<int>(taken_.size()) - valid);
    for (std::size_t k = 0; k < taken_.size(); ++k)
      res_[fmt::format("aor_deg_{}", k + 1)] = taken_[k].r.ok ? taken_[k].r.angle_deg : std::nan("");
    if (steady_) res_["steady_at_s"] = steady_at_ >= 0 ? steady_at_ : std::nan("");
    if (fill_ >= 0) {
      res_["fill_level"] = fill_;
      res_["solid_fraction"] = solid_;
    }
    if (valid == 0 && fail_invalid_) failure_ = "no valid angle-of-repose sample";
    if (log_) {
      if (valid)
        log_->info("observers.{}: AOR = {:.2f} +- {:.2f} deg over {} valid of {} samples (min R^2 {:.3f}); aor.csv and "
                   "pictures in {}",
                   name_, mean, res_["aor_sd_deg"], valid, taken_.size(), r2min,
                   v.output_dir.empty() ? "(no output)" : v.output_dir.string());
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
      w.put(s.r.fitted);
      w.put(s.r.shell_share);
      w.put(s.r.usable_chord);
      w.put(s.r.chord_fraction);
      w.put(s.r.angle_deg);
      w.put(s.r.slope);
      w.put(s.r.intercept);
      w.put(s.r.r_squared);
      w.put<std::uint64_t>(s.r.points_used);
      w.put<std::uint64_t>(s.r.particles_in_slab);
      w.put(s.r.message);
      w.put(s.picture);
    }
    w.put(steady_at_);
    w.put(last_change_);
    w.put<std::uint64_t>(probes_.size());
    for (const auto& p : probes_) {
      w.put(p.first);
      w.put(p.second);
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
      r.get(s.r.fitted);
      r.get(s.r.shell_share);
      r.get(s.r.usable_chord);
      r.get(s.r.chord_fraction);
      r.get(s.r.angle_deg);
      r.get(s.r.slope);
      r.get(s.r.intercept);
      r.get(s.r.r_squared);
      s.r.points_used = static_cast<decltype(s.r.points_used)>(r.get<std::uint64_t>());
      s.r.particles_in_slab = static_cast<decltype(s.r.particles_in_slab)>(r.get<std::uint64_t>());
      r.get(s.r.message);
      r.get(s.picture);
    }
    r.get(steady_at_);
    r.get(last_change_);
    probes_.resize(static_cast<std::size_t>(r.get<std::uint64_t>()));
    for (auto& p : probes_) {
      r.get(p.first);
      r.get(p.second);
    }
    drum_ = drum::find(v, wall_);
  }
  std::string failure() const override { return failure_; }

 private:
  AorOptions options_for(const SimView& v, const DrumFrame& f, Real& th) const {
    AorOptions o = opt_;
    th = thickness_ > 0 ? thickness_ : default_thickness(drum::max_radius(v), f.length);
    o.slab_thickness = th;
    o.slab_start = cover_ ? f.length - th : 0;
    return o;
  }

  // The steadiness test: every probe_interval a measurement without a picture; steady when a least-squares line
  // through the valid probes of the last steady_window seconds (at least five) changes by at most steady_tolerance
  // over the window. It is a test of the trend, not of the scatter: a bed still forgetting its start drifts, a
  // steady one only scatters about its mean.
  void probe(const SimView& v) {
    const Real t = v.time - t0_;
    if (!probes_.empty() && t + 0.5 * v.dt < probes_.back().first + probe_dt_) return;
    const DrumFrame f = drum::analysis_frame(*drum_, v.gravity);
    Real th = 0;
    Real angle = std::nan("");
    try {
      const AorResult r = measure_angle_of_repose(v.state->spheres.x, v.state->spheres.radius, f, options_for(v, f, th));
      if (r.ok && !v.pouring) angle = r.angle_deg;
    } catch (const std::exception&) {
    }
    probes_.emplace_back(t, angle);
    if (!v.output_dir.empty()) write_probes(v.output_dir);
    if (steady_at_ >= 0 || t + 0.5 * v.dt < window_) return;
    Real n = 0, st = 0, sa = 0, stt = 0, sta = 0;
    for (const auto& [pt, pa] : probes_)
      if (pt >= t - window_ - 0.5 * v.dt && std::isfinite(pa)) {
        n += 1;
        st += pt;
        sa += pa;
        stt += pt * pt;
        sta += pt * pa;
      }
    if (n < 5) return;
    const Real den = n * stt - st * st;
    if (!(den > 0)) return;
    last_change_ = std::abs((n * sta - st * sa) / den) * window_;
    if (last_change_ <= tolerance_) {
      steady_at_ = t;
      if (log_)
        log_->info("observers.{}: the AOR is steady at t = {:.3f} s (the last {:g} s changed by {:.2f} deg <= {:g}); "
                   "sampling from t = {:.3f} s",
                   name_, t, window_, last_change_, tolerance_, std::max(start_, t));
    }
  }

  void take(const SimView& v) {
    Sample s;
    s.time = v.time;
    const auto& sp = v.state->spheres;
    const DrumFrame f = drum::analysis_frame(*drum_, v.gravity);
    Real th = 0;
    const AorOptions o = options_for(v, f, th);
    try {
      s.r = measure_angle_of_repose(sp.x, sp.radius, f, o);
    } catch (const std::exception& e) {
      s.r.ok = false;
      s.r.message = e.what();
    }
    if (v.pouring) {  // a bed still being poured has no angle of repose yet, whatever its profile looks like
      s.r.ok = false;
      s.r.message = fmt::format("the bed is still being poured ({} bodies so far)", v.state->bodies.size());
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
      for (const auto& p : s.r.profile) sec.profile.push_back({p.x, p.y, p.used, drop_name(p.drop)});
      sec.has_fit = s.r.fitted;
      sec.valid = s.r.ok;
      sec.shell_band_radius = s.r.shell_band > 0 ? f.radius - s.r.shell_band : 0;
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
        log_->info("observers.{}: sample {} at t = {:.3f} s: AOR = {:.2f} deg (R^2 {:.3f}, {} profile points over {:.0f} "
                   "% of the chord, {:.0f} % of the profile in the shell band, {} particles in the slab)",
                   name_, k, v.time - t0_, s.r.angle_deg, s.r.r_squared, s.r.points_used, 100 * s.r.chord_fraction,
                   100 * s.r.shell_share, s.r.particles_in_slab);
      else if (s.r.fitted)
        log_->warn("observers.{}: sample {} at t = {:.3f} s: INVALID (fit {:.2f} deg not used): {}", name_, k,
                   v.time - t0_, s.r.angle_deg, s.r.message);
      else
        log_->warn("observers.{}: sample {} at t = {:.3f} s: no fit: {}", name_, k, v.time - t0_, s.r.message);
    }
    taken_.push_back(std::move(s));
    if (!v.output_dir.empty()) write_csv(v.output_dir);
  }

  void write_csv(const std::filesystem::path& dir) const {
    std::string t = "sample,time_s,run_time_s,ok,aor_deg,slope,intercept,r_squared,points_used,particles_in_slab,"
                    "shell_share,usable_chord_mm,chord_fraction,fit_deg,picture,reason\n";
    for (std::size_t k = 0; k < taken_.size(); ++k) {
      const auto& s = taken_[k];
      std::string why = s.r.ok ? "" : s.r.message;
      std::replace(why.begin(), why.end(), '"', '\'');
      t += fmt::format("{},{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{:.4f},{:.2f},{:.4f},{:.6g},{},\"{}\"\n", k + 1,
                       s.time, s.time - t0_, s.r.ok ? 1 : 0, s.r.ok ? s.r.angle_deg : std::nan(""), s.r.slope,
                       s.r.intercept, s.r.r_squared, s.r.points_used, s.r.particles_in_slab, s.r.shell_share,
                       1e3 * s.r.usable_chord, s.r.chord_fraction, s.r.fitted ? s.r.angle_deg : std::nan(""),
                       s.picture, why);
    }
    write_file_atomically(dir / "aor.csv", t);
  }

  // The running AOR series of the steadiness test (one row per probe; NaN where no valid fit).
  void write_probes(const std::filesystem::path& dir) const {
    std::string t = "run_time_s,aor_deg\n";
    for (const auto& [pt, pa] : probes_) t += fmt::format("{:.6g},{:.6g}\n", pt, pa);
    write_file_atomically(dir / "aor_probes.csv", t);
  }

  // One seed width at least, the paper's share of its drum's length (8.5 mm of 50 mm = 17 %), at most two seed
  // widths: a fixed two widths would be half of a short drum, where the end walls hold the pile up.
  static Real default_thickness(Real r_max, Real length) {
    const Real two_widths = 4 * r_max;
    if (!(length > 0)) return two_widths;
    return std::clamp<Real>(0.17 * length, 2 * r_max, two_widths);
  }

  static std::string drop_name(ProfilePoint::Drop d) {
    switch (d) {
      case ProfilePoint::Drop::sparse: return "sparse";
      case ProfilePoint::Drop::shell_band: return "shell_band";
      case ProfilePoint::Drop::trimmed: return "trimmed";
      case ProfilePoint::Drop::outlier: return "outlier";
      case ProfilePoint::Drop::none: break;
    }
    return "";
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
  bool steady_ = false;
  Real probe_dt_ = 0.1, window_ = 1.0, tolerance_ = 1.0;
  Real steady_at_ = -1, last_change_ = std::nan("");  // run time the series became steady (< 0: not yet)
  std::vector<std::pair<Real, Real>> probes_;          // (run time, AOR deg or NaN)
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
          ParamSpec::real("thickness", "m", "Slab thickness along the axis (0 = 17 % of the drum length, the paper's share, within one to two widths of the widest particle: 2-4 r_max)")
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
          ParamSpec::real("shell_band", "m", "Profile points this close to the shell are dropped before trimming: the envelope follows the shell there, not the pile (0 = 2 r_max, one width of the widest particle)")
              .non_negative().def(ParamValue(Real(0.0))),
          ParamSpec::real("min_chord_fraction", "", "A sample is invalid when its fitted points span less than this fraction of the fitted line's chord across the drum (0 = no check)")
              .range(0.0, 1.0).def(ParamValue(Real(0.25))),
          ParamSpec::real("outlier_sigma", "", "Refit without points beyond this many robust sigmas (0 = off)").non_negative().def(ParamValue(Real(3.5))),
          ParamSpec::boolean("pictures", "Write aor_sample_K.svg for each sample").def(ParamValue(true)),
          ParamSpec::integer("picture_size", "Picture width and height, px").range(100, 10000).def(800),
          ParamSpec::boolean("steady", "Sample only once the running AOR is steady (probes every probe_interval; steady when a line through the last steady_window s changes by at most steady_tolerance), and not before `start`")
              .def(ParamValue(false)),
          ParamSpec::real("probe_interval", "s", "With steady: time between probe measurements").positive().def(ParamValue(Real(0.1))),
          ParamSpec::real("steady_window", "s", "With steady: the window of the trend test").positive().def(ParamValue(Real(1.0))),
          ParamSpec::real("steady_tolerance", "deg", "With steady: the largest change of the fitted trend over the window")
              .positive().def(ParamValue(Real(1.0))),
          ParamSpec::boolean("fail_on_invalid", "Fail the run (exit 3) when no sample gives a fit").def(ParamValue(false)),
      });
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_observer_aor", "0.1.0", "Angle of repose in the drum as the paper measures it")
