// A minimal valid plugin: one observer that counts its calls, with a schema.
#include "granum/plugin.hpp"

namespace {

class CountingObserver final : public granum::Observer {
 public:
  explicit CountingObserver(long long every) : every_(every) {}
  void on_step(const granum::SimView&) override { ++calls_; }
  long long every(granum::Real) const override { return every_; }
  std::map<std::string, granum::Real> results() const override { return {{"calls", static_cast<double>(calls_)}}; }

 private:
  long long every_;
  long long calls_ = 0;
};

std::unique_ptr<granum::Observer> make(const granum::ParamTable& p, const granum::BuildContext&) {
  return std::make_unique<CountingObserver>(p.integer("every"));
}

void register_all(granum::Registrar& r) {
  r.add_observer("test_counter", &make, "Counts its calls (loader test)",
                 {granum::ParamSpec::integer("every", "steps between calls").above(0).def(1)});
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_test_good", "1.0", "loader test plugin")
