#pragma once
// Observers measure the run: the angle of repose, a mass check, VTK frames, energies. Called every `every()` steps
// (one virtual call, never per particle from the core). results() are the named numbers a calibration study uses.
#include <map>
#include <string>

#include "granum/api/sim_view.hpp"
#include "granum/core/byte_stream.hpp"
#include "granum/export.hpp"

namespace granum {

class GRANUM_API Observer {
 public:
  // Whether the run needs this observer's further steps: `none` = it takes no part in deciding when the run ends
  // (energies, VTK frames), `more` = it has measurements still to take, `done` = it has taken them all. With
  // `duration = "auto"` the run ends at the first observer step after which some observer is `done` and none needs
  // `more` (or at max_duration).
  enum class RunNeed { none, more, done };
  virtual RunNeed run_need() const { return RunNeed::none; }
  virtual ~Observer();
  virtual void on_start(const SimView&) {}
  virtual void on_step(const SimView& view) = 0;
  virtual void on_finish(const SimView&) {}
  // Steps between calls; 0 = only at start and finish.
  virtual long long every(Real dt) const = 0;
  // Named results, e.g. {"aor_mean_deg": 36.2}. Keys are prefixed by the observer's name in results.json.
  virtual std::map<std::string, Real> results() const { return {}; }
  // A failed check (e.g. mass tolerance exceeded): non-empty message makes the run exit with code 3.
  virtual std::string failure() const { return {}; }
  // Checkpoints: everything the observer accumulated since on_start (samples, counters, t0) so that a run restarted
  // from a checkpoint continues exactly as the uninterrupted one; on_start is NOT called again after load_state.
  // load_state gets the restored simulation's view (to look up walls again, as on_start would). An observer that
  // keeps nothing between calls keeps the defaults. Read back exactly what was written: the engine checks.
  virtual void save_state(ByteWriter&) const {}
  virtual void load_state(ByteReader&, const SimView&) {}
};

}  // namespace granum
