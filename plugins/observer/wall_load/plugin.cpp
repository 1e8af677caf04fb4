// observer/wall_load: what the bed does to each wall, as a real drum's load cell and motor would measure it. Every
// `interval` it sums the touching wall contacts: the force on the wall, its moment about the wall's frame origin,
// the torque about the wall's axis, the torque and power of the drive that keeps the wall turning, and the moment
// of the bed's weight about the same axis (which the drive balances in a steady regime).
//
// The moment on the wall from one contact is -[(x_i - o) x F + tau_i]: F and tau_i are the force and the torque
// (about the sphere centre x_i) that the contact puts on the particle, so the pair conserves angular momentum about o.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "granum/plugin.hpp"
#include "granum/plugin_helpers/csv_series.hpp"
#include "granum/settings_schema.hpp"

namespace {

using namespace granum;

struct Load {
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  long long contacts = 0;
};

struct Settings {
  Real interval = 0.01;
  std::string file;
  std::optional<std::vector<std::string>> walls;
  Real average_from = 0;
};

// Each parameter declared once, bound to the field it fills.
const SettingsSchema<Settings>& settings_schema() {
  static const auto s =
      SettingsSchema<Settings>()
          .field(&Settings::interval, ParamSpec::real("interval", "s", "Simulated time between rows").positive().def(0.01))
          .field(&Settings::file, ParamSpec::string("file", "CSV file name in the run folder").def("wall_load.csv"))
          .field(&Settings::walls, ParamSpec::string_list("walls", "Walls to report (default: all)").opt())
          .field(&Settings::average_from,
                 ParamSpec::real("average_from", "s",
                                 "The means average rows from this run time on (never during the pour)")
                     .non_negative()
                     .def(0.0));
  return s;
}

class WallLoadObserver final : public Observer {
 public:
  // The table gives where `walls` was written, for the error naming a wall the scenario does not have.
  WallLoadObserver(const Settings& s, const ParamTable& p)
      : where_(p.where("walls")), key_(p.key_path("walls")), interval_(s.interval), average_from_(s.average_from) {
    csv_.set_file(s.file);
    if (s.walls) names_ = *s.walls;
  }
  long long every(Real dt) const override { return std::max<long long>(1, std::llround(interval_ / dt)); }
  void on_start(const SimView& v) override {
    started_ = true;
    t0_ = v.time;
    pick_walls(v);
    record(v);
  }
  void on_step(const SimView& v) override { record(v); }
  void on_finish(const SimView& v) override {
    if (!csv_.has_step(v.step)) record(v);
    csv_.flush(v);
  }
  std::map<std::string, Real> results() const override {
    std::map<std::string, Real> r;
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const std::string& w = names_[k];
      const Real n = static_cast<Real>(samples_);
      r[w + ".samples"] = n;
      r[w + ".drive_torque_mean_Nm"] = samples_ ? sum_drive_[k] / n : std::nan("");
      r[w + ".drive_power_mean_W"] = samples_ ? sum_power_[k] / n : std::nan("");
      r[w + ".weight_torque_mean_Nm"] = samples_ ? sum_weight_[k] / n : std::nan("");
      for (int d = 0; d < 3; ++d)
        r[fmt::format("{}.force_mean_{}_N", w, "xyz"[d])] = samples_ ? sum_force_[k][d] / n : std::nan("");
    }
    return r;
  }
  // The walls are looked up in on_start; a checkpoint written before it (while pouring) holds no sums.
  void save_state(ByteWriter& w) const override {
    w.put(started_);
    if (!started_) return;
    w.put(t0_), csv_.save(w), w.put<long long>(samples_);
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      w.put(sum_drive_[k]), w.put(sum_power_[k]), w.put(sum_weight_[k]);
      for (int d = 0; d < 3; ++d) w.put(sum_force_[k][d]);
    }
  }
  void load_state(ByteReader& r, const SimView& v) override {
    r.get(started_);
    if (!started_) return;
    pick_walls(v);
    r.get(t0_), csv_.load(r), r.get(samples_);
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      r.get(sum_drive_[k]), r.get(sum_power_[k]), r.get(sum_weight_[k]);
      for (int d = 0; d < 3; ++d) r.get(sum_force_[k][d]);
    }
  }

 private:
  // The walls asked for (all by default), as indices into the view's walls.
  void pick_walls(const SimView& v) {
    const auto& all = *v.wall_names;
    if (names_.empty()) names_ = all;
    walls_.clear();
    for (const auto& n : names_) {
      const auto it = std::find(all.begin(), all.end(), n);
      if (it == all.end()) throw ConfigError(where_, key_, fmt::format("no wall called '{}'", n));
      walls_.push_back(static_cast<Index>(it - all.begin()));
    }
    sum_drive_.assign(walls_.size(), 0), sum_power_.assign(walls_.size(), 0), sum_weight_.assign(walls_.size(), 0);
    sum_force_.assign(walls_.size(), Vec3::Zero());
  }

  void record(const SimView& v) {
    std::vector<Load> load(v.walls->size());
    const auto& sp = v.state->spheres;
    if (v.contacts) {
      for (const ContactRecord& c : v.contacts()) {
        if (c.wall < 0) continue;
        const Vec3 o = (*v.walls)[static_cast<std::size_t>(c.wall)]->frame().origin;
        const Vec3& x = sp.x[static_cast<std::size_t>(c.i)];
        Load& l = load[static_cast<std::size_t>(c.wall)];
        l.force -= c.force;
        l.moment -= (x - o).cross(c.force) + c.torque_i;
        ++l.contacts;
      }
    }
    // The bed's weight and its centre of mass, for the moment of the weight about each wall's axis.
    const auto& b = v.state->bodies;
    Real mass = 0;
    Vec3 mx = Vec3::Zero();
    for (std::size_t k = 0; k < b.size(); ++k) mass += b.mass[k], mx += b.mass[k] * b.x[k];
    const bool averaged = !v.pouring && v.time - t0_ >= average_from_ - 0.5 * v.dt;
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const Wall& w = *(*v.walls)[static_cast<std::size_t>(walls_[k])];
      const Wall::Frame f = w.frame();
      const Load& l = load[static_cast<std::size_t>(walls_[k])];
      const Real axial = l.moment.dot(f.axis);
      const Real drive = -axial;  // what the drive applies to keep the wall on its prescribed motion
      const Real power = drive * w.angular_velocity().dot(f.axis);
      const Real weight = (mx - mass * f.origin).cross(v.gravity).dot(f.axis);
      csv_.rows() += fmt::format("{:.6g},{:.6g},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n",
                           v.time, v.time - t0_, v.step, names_[k], l.force.x(), l.force.y(), l.force.z(), l.moment.x(),
                           l.moment.y(), l.moment.z(), axial, drive, power, weight, l.contacts);
      if (averaged) {
        sum_drive_[k] += drive, sum_power_[k] += power, sum_weight_[k] += weight;
        sum_force_[k] += l.force;
      }
    }
    if (averaged) ++samples_;
    csv_.observed(v);
  }

  SourceLocation where_;
  std::string key_;
  Real interval_ = 0.01, average_from_ = 0, t0_ = 0;
  std::vector<std::string> names_;
  std::vector<Index> walls_;
  series::CsvSeries csv_{
      "time_s,run_time_s,step,wall,fx_N,fy_N,fz_N,mx_Nm,my_Nm,mz_Nm,axial_torque_Nm,drive_torque_Nm,drive_power_W,"
      "weight_torque_Nm,contacts\n"};
  long long samples_ = 0;
  bool started_ = false;
  std::vector<Real> sum_drive_, sum_power_, sum_weight_;
  std::vector<Vec3> sum_force_;
};

std::unique_ptr<Observer> make(const ParamTable& p, const BuildContext& ctx) {
  (void)ctx;
  return std::make_unique<WallLoadObserver>(settings_schema().read(p), p);
}

void register_all(Registrar& r) {
  r.add_observer(
      "wall_load", &make,
      "CSV of the force and moment the bed puts on each wall, the drive torque and power that keep it moving, and the "
      "moment of the bed's weight about the wall's axis; means after the pour as results",
      settings_schema().specs());
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_observer_wall_load", "0.1.0",
              "Wall forces, drive torque and power, and the bed's weight moment over time (CSV)")
