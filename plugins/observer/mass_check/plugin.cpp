// observer/mass_check: mass and bulk density of the particles inside a cylindrical vessel at the end of the run
// (granum/analysis/mass_check.hpp: bodies cut by the wall, base or rim plane count with the part of their union
// volume inside), compared with a measured mass (or a measured bulk density x vessel volume) when given. The
// paper validated its DEM seed mass against a vessel of inner radius 47.5 mm and height 45 mm; the defaults are
// that vessel. With a tolerance, |relative error| > tolerance fails the run (exit code 3).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>
#include <optional>

#include "granum/analysis/mass_check.hpp"
#include "granum/core/atomic_file.hpp"
#include "granum/plugin.hpp"
#include "granum/settings_schema.hpp"

namespace {

using namespace granum;

struct Settings {
  std::optional<std::string> wall;
  Vec3 base_centre = Vec3::Zero(), axis = Vec3::UnitZ();
  std::optional<Real> inner_radius, height, measured_mass, measured_bulk_density, tolerance;
  int resolution = 24;
};

// Each parameter declared once, bound to the field it fills.
const SettingsSchema<Settings>& settings_schema() {
  static const auto s =
      SettingsSchema<Settings>()
          .field(&Settings::wall, ParamSpec::string("wall", "Take base centre and axis (and radius, unless given) from "
                                                    "this wall's frame").opt().names_a("walls"))
          .field(&Settings::base_centre,
                 ParamSpec::vec3("base_centre", "m", "Centre of the vessel's inner bottom").def(Vec3(0, 0, 0)))
          .field(&Settings::axis, ParamSpec::vec3("axis", "", "Vessel axis, bottom to top").def(Vec3(0, 0, 1)))
          .field(&Settings::inner_radius,
                 ParamSpec::real("inner_radius", "m", "Inner radius (default 0.0475, the paper's vessel; or the wall's)")
                     .positive()
                     .opt())
          .field(&Settings::height,
                 ParamSpec::real("height", "m", "Height counted, bottom to rim plane (default 0.045, the paper's vessel)")
                     .positive()
                     .opt())
          .field(&Settings::measured_mass,
                 ParamSpec::real("measured_mass", "kg", "Measured mass of the filled vessel").positive().opt())
          .field(&Settings::measured_bulk_density,
                 ParamSpec::real("measured_bulk_density", "kg/m^3",
                                 "Measured bulk density (measured mass = this x vessel volume)")
                     .positive()
                     .opt())
          .field(&Settings::tolerance,
                 ParamSpec::real("tolerance", "", "Largest accepted |relative error| of the mass; larger fails the run")
                     .positive()
                     .opt())
          .field(&Settings::resolution,
                 ParamSpec::integer("resolution", "Grid cells per smallest radius for bodies cut by the vessel boundary")
                     .range(2, 1000)
                     .def(24));
  return s;
}

class MassCheckObserver final : public Observer {
 public:
  // The table gives the positions of the keys the cross-checks below refuse.
  MassCheckObserver(const Settings& s, const ParamTable& p, const BuildContext& ctx)
      : name_(ctx.name), log_(ctx.log) {
    if (s.wall) wall_ = *s.wall;
    vessel_.base_centre = s.base_centre;
    vessel_.axis = s.axis;
    if (!(vessel_.axis.norm() > 0)) p.fail("axis", "the vessel axis must not be zero");
    vessel_.axis.normalize();
    if (s.inner_radius) radius_ = *s.inner_radius;
    if (s.height) height_ = *s.height;
    if (s.measured_mass && s.measured_bulk_density)
      p.fail("measured_bulk_density", "give measured_mass or measured_bulk_density, not both");
    measured_mass_ = s.measured_mass;
    measured_density_ = s.measured_bulk_density;
    if (s.tolerance && !measured_mass_ && !measured_density_)
      p.fail("tolerance", "a tolerance needs measured_mass or measured_bulk_density");
    tolerance_ = s.tolerance;
    resolution_ = s.resolution;
  }

  long long every(Real) const override { return 0; }
  void on_step(const SimView&) override {}

  void on_finish(const SimView& v) override {
    CylindricalVessel ves = vessel_;
    ves.inner_radius = radius_ > 0 ? radius_ : 0.0475;
    ves.height = height_ > 0 ? height_ : 0.045;
    if (!wall_.empty()) {
      const Wall* w = nullptr;
      for (std::size_t k = 0; k < v.walls->size(); ++k)
        if ((*v.wall_names)[k] == wall_) w = (*v.walls)[k];
      if (!w) {
        failure_ = "no wall called \"" + wall_ + "\"";
        return;
      }
      const auto f = w->frame();
      ves.base_centre = f.origin;
      ves.axis = f.axis.normalized();
      if (radius_ <= 0 && f.radius > 0) ves.inner_radius = f.radius;
    }
    const auto& sp = v.state->spheres;
    const auto& b = v.state->bodies;
    std::vector<Real> vol(b.size());
    for (std::size_t k = 0; k < b.size(); ++k) vol[k] = (*v.shapes)[static_cast<std::size_t>(b.shape[k])].volume;
    MassCheckOptions o;
    o.resolution = resolution_;
    Real measured = 0;
    if (measured_mass_) measured = *measured_mass_;
    if (measured_density_) measured = *measured_density_ * kPi * ves.inner_radius * ves.inner_radius * ves.height;
    if (measured > 0) o.measured_mass = measured;
    const MassCheckResult r = mass_in_vessel_clumps(sp.x, sp.radius, sp.body, b.mass, vol, ves, o);
    res_["mass_kg"] = r.mass;
    res_["bulk_density"] = r.bulk_density;
    res_["solid_fraction"] = r.solid_fraction;
    res_["vessel_volume_m3"] = r.vessel_volume;
    res_["bodies_inside"] = static_cast<Real>(r.bodies_inside);
    res_["bodies_cut"] = static_cast<Real>(r.bodies_cut);
    if (measured > 0) {
      res_["measured_mass_kg"] = measured;
      res_["relative_error"] = *r.relative_error;
    }
    std::string text = fmt::format(
        "# observers.{}: particles inside the vessel (inner radius {:.4g} m, height {:.4g} m) at t = {:.6g} s\n"
        "mass_kg = {:.6g}\nbulk_density_kg_m3 = {:.6g}\nsolid_fraction = {:.6g}\nvessel_volume_m3 = {:.6g}\n"
        "bodies_inside = {}\nbodies_cut = {}\n",
        name_, ves.inner_radius, ves.height, v.time, r.mass, r.bulk_density, r.solid_fraction, r.vessel_volume,
        r.bodies_inside, r.bodies_cut);
    if (measured > 0) {
      text += fmt::format("measured_mass_kg = {:.6g}\nrelative_error = {:.6g}\n", measured, *r.relative_error);
      if (tolerance_ && std::abs(*r.relative_error) > *tolerance_)
        failure_ = fmt::format("mass in the vessel {:.4g} kg (bulk density {:.4g} kg/m^3) differs from the measured {:.4g} "
                               "kg by {:+.1f} %, more than the tolerance {:.1f} %",
                               r.mass, r.bulk_density, measured, 100 * *r.relative_error, 100 * *tolerance_);
      text += fmt::format("tolerance = {}\npassed = {}\n", tolerance_ ? fmt::format("{:.6g}", *tolerance_) : "none",
                          failure_.empty() ? "true" : "false");
    }
    if (!v.output_dir.empty()) write_file_atomically(v.output_dir / fmt::format("{}.txt", name_.empty() ? "mass_check" : name_), text);
    if (log_) {
      log_->info("observers.{}: {:.4g} kg in the vessel ({} bodies inside, {} cut), bulk density {:.4g} kg/m^3, solid "
                 "fraction {:.3f}{}",
                 name_, r.mass, r.bodies_inside, r.bodies_cut, r.bulk_density, r.solid_fraction,
                 measured > 0 ? fmt::format("; measured {:.4g} kg: error {:+.1f} %", measured, 100 * *r.relative_error) : "");
    }
  }

  std::map<std::string, Real> results() const override { return res_; }
  std::string failure() const override { return failure_; }

 private:
  std::string name_;
  spdlog::logger* log_;
  std::string wall_;
  CylindricalVessel vessel_;
  Real radius_ = 0, height_ = 0;
  std::optional<Real> measured_mass_, measured_density_, tolerance_;
  int resolution_ = 24;
  std::map<std::string, Real> res_;
  std::string failure_;
};

std::unique_ptr<Observer> make(const ParamTable& p, const BuildContext& ctx) {
  return std::make_unique<MassCheckObserver>(settings_schema().read(p), p, ctx);
}

void register_all(Registrar& r) {
  r.add_observer(
      "mass_check", &make,
      "Mass and bulk density of the particles inside a cylindrical vessel at the end of the run (default: the "
      "paper's vessel, inner radius 47.5 mm, height 45 mm), against a measured mass; tolerance exceeded = exit 3",
      settings_schema().specs());
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_observer_mass_check", "0.1.0", "Mass and bulk density in a vessel vs a measurement")
