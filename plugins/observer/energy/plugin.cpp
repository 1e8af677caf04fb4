// observer/energy: energies and contacts over time as CSV (energy.csv): translational and rotational kinetic energy,
// the elastic energy the contact model reports (approximate), particle-particle and particle-wall contacts and the
// mean coordination number (2 x particle-particle sphere contacts / bodies).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>

#include "granum/plugin.hpp"
#include "granum/plugin_helpers/csv_series.hpp"
#include "granum/settings_schema.hpp"

namespace {

using namespace granum;

struct Settings {
  Real interval = 0.01;
  std::string file;
  Real average_from = 0;
};

// Each parameter declared once, bound to the field it fills.
const SettingsSchema<Settings>& settings_schema() {
  static const auto s =
      SettingsSchema<Settings>()
          .field(&Settings::interval, ParamSpec::real("interval", "s", "Simulated time between rows").positive().def(0.01))
          .field(&Settings::file, ParamSpec::string("file", "CSV file name in the run folder").def("energy.csv"))
          .field(&Settings::average_from,
                 ParamSpec::real("average_from", "s", "coordination_number_mean averages rows from this run time on")
                     .non_negative()
                     .def(0.0));
  return s;
}

class EnergyObserver final : public Observer {
 public:
  EnergyObserver(const Settings& s, const BuildContext& ctx)
      : name_(ctx.name), log_(ctx.log), interval_(s.interval), average_from_(s.average_from) {
    csv_.set_file(s.file);
  }
  long long every(Real dt) const override { return std::max<long long>(1, std::llround(interval_ / dt)); }
  void on_start(const SimView& v) override {
    t0_ = v.time;
    record(v);
  }
  void on_step(const SimView& v) override { record(v); }
  void on_finish(const SimView& v) override {
    if (!csv_.has_step(v.step)) record(v);
    csv_.flush(v);
    res_["kinetic_J"] = v.kinetic_energy;
    res_["rotational_J"] = v.rotational_energy;
    res_["elastic_J"] = v.elastic_energy;
    res_["contacts"] = static_cast<Real>(v.n_contacts);
    res_["wall_contacts"] = static_cast<Real>(v.n_wall_contacts);
    res_["coordination_number"] = cn(v);
    res_["coordination_number_mean"] = n_avg_ ? cn_sum_ / n_avg_ : std::nan("");
  }
  std::map<std::string, Real> results() const override { return res_; }
  void save_state(ByteWriter& w) const override {
    w.put(t0_);
    csv_.save(w);
    w.put(cn_sum_);
    w.put(n_avg_);
  }
  void load_state(ByteReader& r, const SimView&) override {
    r.get(t0_);
    csv_.load(r);
    r.get(cn_sum_);
    r.get(n_avg_);
  }

 private:
  static Real cn(const SimView& v) {
    const auto n = v.state->bodies.size();
    return n ? 2.0 * static_cast<Real>(v.n_contacts) / static_cast<Real>(n) : 0.0;
  }
  void record(const SimView& v) {
    const Real c = cn(v);
    if (v.time - t0_ >= average_from_ - 0.5 * v.dt) {
      cn_sum_ += c;
      ++n_avg_;
    }
    csv_.rows() += fmt::format("{:.6g},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{:.4f}\n", v.time, v.time - t0_, v.step,
                         v.kinetic_energy, v.rotational_energy, v.elastic_energy,
                         v.kinetic_energy + v.rotational_energy + v.elastic_energy, v.n_contacts, v.n_wall_contacts,
                         v.state->bodies.size(), c);
    csv_.observed(v);
  }

  std::string name_;
  spdlog::logger* log_;
  Real interval_ = 0.01, average_from_ = 0, t0_ = 0;
  series::CsvSeries csv_{
      "time_s,run_time_s,step,kinetic_J,rotational_J,elastic_J,total_J,contacts,wall_contacts,bodies,"
      "coordination_number\n"};
  Real cn_sum_ = 0;
  long long n_avg_ = 0;
  std::map<std::string, Real> res_;
};

std::unique_ptr<Observer> make(const ParamTable& p, const BuildContext& ctx) {
  return std::make_unique<EnergyObserver>(settings_schema().read(p), ctx);
}

void register_all(Registrar& r) {
  r.add_observer("energy", &make,
                 "CSV of kinetic (translational, rotational) and elastic energy, contact counts and coordination "
                 "number over time",
                 settings_schema().specs());
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_observer_energy", "0.1.0", "Energies and contact counts over time (CSV)")
