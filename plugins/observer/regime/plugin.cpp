// observer/regime: is the drum in the rolling regime the AOR method assumes? Froude number Fr = omega^2 R / g from
// the drum's rotation, Mellmann's regime windows (granum/analysis/regime.hpp), and the free-surface shape every
// `interval` (flat = rolling; S-shaped = cascading; bowed or scattered = not rolling) from the profile of a slab at
// mid-length (classify_drum_surface: the profile next to the shell is dropped and deviations below the grain size are
// roughness, so a small drum's rolling bed is not called curved). Warns when the regime is not rolling. Also reports
// the settled bed (docs/physics.md §9): the fill level (fraction of the drum volume under the bed surface) and the solid
// fraction — whichever the scenario did not fix.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>

#include "granum/plugin_helpers/drum_common.hpp"
#include "granum/analysis/regime.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/plugin.hpp"

namespace {

using namespace granum;

class RegimeObserver final : public Observer {
 public:
  RegimeObserver(const ParamTable& p, const BuildContext& ctx) : name_(ctx.name), log_(ctx.log) {
    if (p.has("wall")) wall_ = p.string("wall");
    interval_ = p.real("interval");
    start_ = p.real("start");
    shape_opt_.max_bow_ratio = p.real("max_bow_ratio");
    shape_opt_.max_s_ratio = p.real("max_s_ratio");
    shape_opt_.min_r_squared = p.real("min_r_squared");
    shape_opt_.shell_band = p.real("shell_band");
    shape_opt_.roughness = p.real("roughness");
    shape_opt_.max_rms_roughness = p.real("max_rms_roughness");
  }
  long long every(Real dt) const override { return std::max<long long>(1, std::llround(interval_ / dt)); }

  void on_start(const SimView& v) override {
    t0_ = v.time;
    drum_ = drum::find(v, wall_);
    if (!drum_) {
      if (log_) log_->warn("observers.{}: no drum wall; nothing to classify", name_);
      return;
    }
  }

  void on_step(const SimView& v) override {
    if (!drum_ || v.time - t0_ < start_) return;
    if (!bed_.ok) {  // the bed at the first check (after pouring and settling)
      bed_ = drum::bed_metrics(v, *drum_);
      if (bed_.ok && log_)
        log_->info("observers.{}: bed: {} bodies, particle volume {:.4g} m^3; fill level {:.1f} % of the drum volume "
                   "{:.4g} m^3 (bed-surface estimate), solid fraction {:.3f}",
                   name_, bed_.bodies, bed_.particle_volume, 100 * bed_.fill_level, bed_.drum_volume,
                   bed_.solid_fraction);
    }
    const Real w = drum_->angular_velocity().norm();
    const Real g = v.gravity.norm();
    if (w > 0 && g > 0) froude_ = froude_number(w, drum_->frame().radius, g);
    const DrumFrame f = drum::analysis_frame(*drum_, v.gravity);
    ++checks_;
    try {
      const SurfaceShape s = classify_drum_surface(v.state->spheres.x, v.state->spheres.radius, f, shape_opt_);
      if (s.flat) ++flat_;
      last_bow_ = s.length > 0 ? s.sagitta / s.length : 0;
      last_s_ = s.length > 0 ? s.s_amplitude / s.length : 0;
      last_tol_ = s.s_tolerance;
      last_rms_ = s.rms_residual;
      const auto reg = surface_regime(s);
      rows_ += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{}\n",
                           v.time - t0_, froude_, s.r_squared, last_bow_, last_s_, s.flat ? 1 : 0, s.length, s.rms_residual,
                           s.bow_tolerance, s.s_tolerance, s.bowed ? 1 : 0, s.s_shaped ? 1 : 0, s.scattered ? 1 : 0,
                           reg ? regime_name(*reg) : std::string_view("not rolling"));
    } catch (const std::exception& e) {
      rows_ += fmt::format("{:.6g},{:.6g},,,,0,,,,,,,,no profile\n", v.time - t0_, froude_);
    }
    if (!v.output_dir.empty())
      write_file_atomically(v.output_dir / "regime.csv",
                            "run_time_s,froude,r_squared,bow_ratio,s_ratio,flat,length_m,rms_residual_m,"
                            "bow_tolerance_m,s_tolerance_m,bowed,s_shaped,scattered,surface_regime\n" +
                                rows_);
  }

  void on_finish(const SimView& v) override {
    if (!drum_) return;
    const Real w = drum_->angular_velocity().norm();
    if (w > 0 && v.gravity.norm() > 0) froude_ = froude_number(w, drum_->frame().radius, v.gravity.norm());
    const DrumRegime nominal = nominal_regime(froude_);
    res_["froude"] = froude_;
    res_["regime_code"] = static_cast<Real>(static_cast<int>(nominal));  // 0 slipping ... 2 rolling ... 5 centrifuging
    res_["flat_fraction"] = checks_ ? static_cast<Real>(flat_) / checks_ : std::nan("");
    res_["checks"] = checks_;
    if (bed_.ok) {
      res_["fill_level"] = bed_.fill_level;
      res_["solid_fraction"] = bed_.solid_fraction;
      res_["bodies"] = static_cast<Real>(bed_.bodies);
    }
    if (!log_) return;
    log_->info("observers.{}: Fr = {:.3g} (nominal regime: {}); surface flat in {} of {} checks", name_, froude_,
               regime_name(nominal), flat_, checks_);
    if (nominal != DrumRegime::Rolling)
      log_->warn("observers.{}: Fr = {:.3g} is outside the rolling window by Mellmann's classification ({}): the AOR "
                 "method assumes a rolling bed",
                 name_, froude_, regime_name(nominal));
    if (checks_ > 0 && 2 * flat_ < checks_)
      log_->warn("observers.{}: the free surface was not flat in most checks (last bow/length {:.3f}, S/length {:.3f}, "
                 "tolerance {:.3g} m, rms residual {:.3g} m): not a rolling regime, the AOR fit is questionable",
                 name_, last_bow_, last_s_, last_tol_, last_rms_);
  }
  std::map<std::string, Real> results() const override { return res_; }
  void save_state(ByteWriter& w) const override {
    w.put(t0_);
    w.put(bed_);
    w.put(froude_);
    w.put(last_bow_);
    w.put(last_s_);
    w.put(last_tol_);
    w.put(last_rms_);
    w.put(checks_);
    w.put(flat_);
    w.put(rows_);
  }
  void load_state(ByteReader& r, const SimView& v) override {
    r.get(t0_);
    r.get(bed_);
    r.get(froude_);
    r.get(last_bow_);
    r.get(last_s_);
    r.get(last_tol_);
    r.get(last_rms_);
    r.get(checks_);
    r.get(flat_);
    r.get(rows_);
    drum_ = drum::find(v, wall_);
  }

 private:
  std::string name_;
  spdlog::logger* log_;
  std::string wall_;
  Real interval_ = 1, start_ = 0, t0_ = 0;
  SurfaceShapeOptions shape_opt_;
  const Wall* drum_ = nullptr;
  drum::BedMetrics bed_;
  Real froude_ = 0, last_bow_ = 0, last_s_ = 0, last_tol_ = 0, last_rms_ = 0;
  int checks_ = 0, flat_ = 0;
  std::string rows_;
  std::map<std::string, Real> res_;
};

std::unique_ptr<Observer> make(const ParamTable& p, const BuildContext& ctx) {
  return std::make_unique<RegimeObserver>(p, ctx);
}

void register_all(Registrar& r) {
  SurfaceShapeOptions d;
  r.add_observer("regime", &make,
                 "Drum regime: Froude number, Mellmann's windows and the free-surface shape (warns when not rolling); "
                 "reports the settled fill level and solid fraction; regime.csv",
                 {
                     ParamSpec::string("wall", "Drum wall (default: the first wall with a drum frame)").opt().names_a("walls"),
                     ParamSpec::real("interval", "s", "Time between surface-shape checks").positive().def(ParamValue(Real(1.0))),
                     ParamSpec::real("start", "s", "First check this long after the run starts").non_negative().def(ParamValue(Real(1.0))),
                     ParamSpec::real("max_bow_ratio", "", "Bow (sagitta) / profile length above which the surface is curved").positive().def(ParamValue(Real(d.max_bow_ratio))),
                     ParamSpec::real("max_s_ratio", "", "S-amplitude / profile length above which the surface is S-shaped").positive().def(ParamValue(Real(d.max_s_ratio))),
                     ParamSpec::real("min_r_squared", "", "Linear-fit R^2 below which the surface is scattered (0 = off: R^2 grows with the slope and length of the profile; the scatter is judged by max_rms_roughness)").range(0.0, 1.0).def(ParamValue(Real(0.0))),
                     ParamSpec::real("shell_band", "m", "Profile points this close to the shell are dropped: the envelope follows the shell there (0 = 2 r_max, one width of the widest particle)").non_negative().def(ParamValue(Real(0.0))),
                     ParamSpec::real("roughness", "m", "Grain-scale roughness: bow and S amplitude up to max(ratio x length, this) count as flat (0 = the mean sphere diameter in the slab)").non_negative().def(ParamValue(Real(0.0))),
                     ParamSpec::real("max_rms_roughness", "", "Rms residual about the fitted line / roughness above which the surface is scattered (stepped or humped)").positive().def(ParamValue(Real(d.max_rms_roughness))),
                 });
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_observer_regime", "0.1.0", "Drum regime (Froude number, surface shape) and bed fill level")
