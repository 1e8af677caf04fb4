// Checkpoint/restart: a simulation restored from a checkpoint ends bit for bit as the uninterrupted one
// (also with another thread count); corrupt, truncated, foreign and mismatched checkpoints are refused with a clear
// error. The end-to-end test with a real kill -9 is tests/integration/checkpoint_restart.sh.
#include <boost/crc.hpp>
#include <catch2/catch.hpp>
#include <algorithm>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine_test_helpers.hpp"
#include "granum/engine/checkpoint.hpp"
#include "granum/version.hpp"

using namespace granum;
using namespace granum::test;
namespace fs = std::filesystem;

namespace {

// Accumulates a running sum of body 0's height every 7 steps: state that only a checkpoint can carry over.
class SumObserver final : public Observer {
 public:
  void on_start(const SimView& v) override { t0 = v.time; }
  void on_step(const SimView& v) override {
    sum += v.state->bodies.x[0].z();
    ++calls;
  }
  long long every(Real) const override { return 7; }
  std::map<std::string, Real> results() const override { return {{"sum", sum}, {"calls", calls}, {"t0", t0}}; }
  void save_state(ByteWriter& w) const override {
    w.put(t0);
    w.put(sum);
    w.put(calls);
  }
  void load_state(ByteReader& r, const SimView&) override {
    r.get(t0);
    r.get(sum);
    r.get(calls);
  }
  Real t0 = -1, sum = 0, calls = 0;
};

struct Crash {};

// Spheres and 3-sphere clumps in a turning drum: pair, wall and rolling history, rotation, rebuilds.
std::unique_ptr<Simulation> make_sim(int threads, Real duration, std::function<void(const Simulation&)> ck = {},
                                     Real ck_interval = 0, int n_shapes = 2, int reorder_every = 0) {
  SimulationSetup s;
  const Index mp = s.materials.add(material("p", 1e6, 0.3, 1000));
  const Index mw = s.materials.add(material("steel", 7e10, 0.3, 7800));
  s.interactions = InteractionTable(2);
  for (Index a = 0; a < 2; ++a)
    for (Index b = 0; b < 2; ++b) set_pair(s.interactions, a, b, 0.4, 0.5, 0.1);
  const Real r = 2e-3;
  s.shapes = {sphere_class(r, mp), clump_class({Vec3(-r, 0, 0), Vec3::Zero(), Vec3(r, 0, 0)}, {0.8 * r, r, 0.8 * r}, mp)};
  s.shapes.resize(static_cast<std::size_t>(n_shapes), s.shapes.back());
  s.contact = model(HMCdt{});
  s.integrator = verlet();
  s.dt_rayleigh_fraction = 0.3;
  s.threads = threads;
  s.contact_chunk = 64;  // several chunks, so two threads really share the work
  s.duration = duration;
  s.checkpoint_interval = ck_interval;
  s.checkpoint = std::move(ck);
  s.checks.every = 50;
  s.reorder_every = reorder_every;
  s.reorder_min_spheres = 0;  // renumber this small system too
  DrumConfig d;
  d.inner_diameter = 0.05;
  d.inner_length = 0.014;
  d.plate_angle_deg = 90;
  d.rpm = 30;
  d.shell_material = d.base_material = d.cover_material = mw;
  s.walls.push_back(own<Wall>(std::make_unique<DrumWall>(d)));
  s.observers.push_back(own<Observer>(std::make_unique<SumObserver>()));
  s.observer_names = {"sum"};
  auto sim = std::make_unique<Simulation>(std::move(s));
  const Real R = 0.025, h = 2.3 * r;
  int k = 0;
  for (Real y = 1.2 * r; y < 0.014 - 1.2 * r; y += h)
    for (Real x = -R; x < R; x += 2 * h)
      for (Real z = -R; z < 0.2 * R; z += h) {
        const Vec3 p(x, y, z);
        const Index shape = (k++ % 3 == 0) ? 1 : 0;
        if (std::hypot(p.x(), p.z()) < R - 3.5 * r && sim->is_free(shape, p, Quat::Identity()))
          sim->add_body(shape, p, Quat::Identity(), Vec3(0, 0, -0.05));
      }
  return sim;
}

std::string save(const Simulation& sim) {
  ByteWriter w;
  sim.save_state(w);
  return w.take();
}

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("granum_ck_" + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

}  // namespace

TEST_CASE("checkpoint: a restored simulation continues bit for bit, with 1 or 2 threads", "[engine][checkpoint]") {
  // also with the bodies renumbered in space order every 2 rebuilds (the ids and the renumbering count travel)
  const int reorder = GENERATE(0, 2);
  INFO("reorder_every " << reorder);
  auto a = make_sim(1, 0, {}, 0, 2, reorder);
  REQUIRE(a->state().bodies.size() > 40);
  a->steps(700);
  const std::string blob = save(*a);
  a->steps(900);
  REQUIRE(a->n_contacts() > 20);
  REQUIRE(a->n_wall_contacts() > 5);
  const auto& ids = a->state().bodies.id;
  CHECK(std::is_sorted(ids.begin(), ids.end()) == (reorder == 0));  // renumbered when asked
  for (int threads : {1, 2}) {
    auto b = make_sim(threads, 0, {}, 0, 2, reorder);
    ByteReader r(blob);
    b->load_state(r);
    CHECK(b->step_count() == 700);
    b->steps(900);
    INFO("threads " << threads << ", rebuilds " << a->n_rebuilds() << " / " << b->n_rebuilds());
    CHECK(b->state_digest() == a->state_digest());
    CHECK(std::memcmp(a->state().bodies.L.data(), b->state().bodies.L.data(), a->state().bodies.L.size() * sizeof(Vec3)) == 0);
    CHECK(b->n_rebuilds() == a->n_rebuilds());
  }
  // the digest really sees the state: one more step changes it
  const auto d = a->state_digest();
  a->step();
  CHECK(a->state_digest() != d);
}

TEST_CASE("checkpoint: run() interrupted mid-way and resumed gives the uninterrupted results",
          "[engine][checkpoint]") {
  auto full = make_sim(1, 0.15);
  full->run();
  const auto want = full->results();
  REQUIRE(want.at("sum.calls") > 50);
  // A run that "crashes" right after its third checkpoint (what kill -9 does, minus the process).
  std::string last;
  int n = 0;
  auto crashing = make_sim(
      2, 0.15,
      [&](const Simulation& s) {
        last = save(s);
        if (++n == 3) throw Crash{};
      },
      0.03);
  CHECK_THROWS_AS(crashing->run(), Crash);
  REQUIRE(n == 3);
  auto resumed = make_sim(1, 0.15);
  ByteReader r(last);
  resumed->load_state(r);
  CHECK(resumed->step_count() < full->step_count());
  resumed->run();
  CHECK(resumed->step_count() == full->step_count());
  CHECK(resumed->state_digest() == full->state_digest());
  CHECK(resumed->results() == want);  // observer state: every accumulated sample, t0 not reset
}

TEST_CASE("checkpoint files: round trip, and corrupt, truncated or foreign files are refused", "[engine][checkpoint]") {
  auto a = make_sim(1, 0);
  a->steps(300);
  CheckpointHeader h;
  h.granum_version = GRANUM_VERSION_STRING;
  h.run_dir = "/tmp/run";
  h.scenario = "/tmp/s.toml";
  h.overrides = {"simulation.seed=3"};
  h.resolved_scenario = "[simulation]\nseed = 3\n";
  h.step = a->step_count();
  h.time = a->time();
  const fs::path f = temp_file("ok.gck");
  write_checkpoint(f, h, *a);
  const CheckpointFile back = read_checkpoint(f);
  CHECK(back.header.overrides == h.overrides);
  CHECK(back.header.resolved_scenario == h.resolved_scenario);
  CHECK(back.header.step == 300);
  CHECK(back.state == save(*a));
  const std::string bytes = slurp(f);
  auto refused = [&](const std::string& name, const std::string& content, const std::string& why) {
    const fs::path g = temp_file(name);
    spit(g, content);
    try {
      read_checkpoint(g);
      FAIL("accepted " << name);
    } catch (const CheckpointError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(g.string()) != std::string::npos);
      CHECK(std::string(e.what()).find(why) != std::string::npos);
    }
    fs::remove(g);
  };
  refused("truncated.gck", bytes.substr(0, bytes.size() / 2), "checksum");
  refused("empty.gck", "", "not a Granum checkpoint");
  refused("text.gck", "[simulation]\nduration = 1\n", "not a Granum checkpoint");
  std::string flipped = bytes;
  flipped[flipped.size() / 3] ^= 0x10;
  refused("flipped.gck", flipped, "checksum");
  // another format version, with a valid checksum: refused for the version, not as garbage
  std::string other = bytes.substr(0, bytes.size() - 4);
  const std::uint32_t v = 99;
  std::memcpy(other.data() + 8, &v, sizeof v);
  boost::crc_32_type crc;
  crc.process_bytes(other.data(), other.size());
  const std::uint32_t c = crc.checksum();
  other.append(reinterpret_cast<const char*>(&c), sizeof c);
  refused("format.gck", other, "format version 99");
  // another Granum version
  CheckpointHeader old = h;
  old.granum_version = "0.0.1";
  const fs::path g = temp_file("old.gck");
  write_checkpoint(g, old, *a);
  CHECK_THROWS_WITH(read_checkpoint(g), Catch::Contains("written by Granum 0.0.1"));
  CHECK_THROWS_WITH(read_checkpoint(temp_file("missing.gck")), Catch::Contains("cannot open"));
  fs::remove(g);
  fs::remove(f);
}

TEST_CASE("checkpoint state into a different simulation is refused", "[engine][checkpoint]") {
  auto a = make_sim(1, 0);
  a->steps(50);
  const std::string blob = save(*a);
  auto other = make_sim(1, 0, {}, 0, 3);  // one more shape class
  ByteReader r(blob);
  CHECK_THROWS_WITH(other->load_state(r), Catch::Contains("number of shape classes"));
  ByteReader cut(std::string_view(blob).substr(0, blob.size() - 100));
  auto b = make_sim(1, 0);
  CHECK_THROWS_AS(b->load_state(cut), CheckpointError);
}

TEST_CASE("instability detection names the step, the body and the likely cause", "[engine][checkpoint]") {
  auto msg = [](auto&& f) {
    try {
      f();
    } catch (const SimulationError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  {  // a non-finite velocity
    auto s = make_sim(1, 0);
    s->run();  // defines the domain
    s->set_body_velocity(3, Vec3(std::nan(""), 0, 0), Vec3::Zero());
    const auto m = msg([&] { s->check_health(); });
    CHECK_THAT(m, Catch::Contains("body 3 has a non-finite state") && Catch::Contains("Rayleigh"));
  }
  {  // the same met by a neighbour rebuild inside the step's parallel region (2 threads): the error is carried out
     // of the region and reported, not a crash (an exception cannot leave an OpenMP region)
    // The NaN displacement makes the rebuild due; the grid meets the body in the same step.
    auto s = make_sim(2, 0);
    s->run();
    s->set_body_velocity(3, Vec3(std::nan(""), 0, 0), Vec3::Zero());
    const long long before = s->step_count();
    const auto m = msg([&] { s->step(); });
    CHECK(s->step_count() == before);  // the step did not complete
    CHECK_THAT(m, Catch::Contains("body 3 has a non-finite state"));
  }
  {  // a body shot out of the drum
    auto s = make_sim(1, 0);
    s->run();
    s->set_body_velocity(5, Vec3(0, 0, 2000), Vec3::Zero());
    const auto m = msg([&] { s->steps(200); });
    CHECK_THAT(m, Catch::Contains("body 5") && Catch::Contains("left the domain") && Catch::Contains("passed through a wall"));
  }
  {  // a deep overlap: two bodies driven into each other far faster than the soft contact can stop them
    auto s = make_sim(1, 0);
    s->run();
    const auto& b = s->state().bodies;
    std::size_t i = 0, j = 1;
    Real best = 1;
    for (std::size_t k = 1; k < b.size(); ++k)
      if ((b.x[k] - b.x[0]).norm() < best) best = (b.x[j = k] - b.x[i]).norm();
    const Vec3 u = (b.x[j] - b.x[i]).normalized();
    s->set_body_velocity(static_cast<Index>(i), 30 * u, Vec3::Zero());
    s->set_body_velocity(static_cast<Index>(j), -30 * u, Vec3::Zero());
    const auto m = msg([&] {
      for (int k = 0; k < 60; ++k) {
        s->step();
        s->check_health();
      }
    });
    CHECK_THAT(m, Catch::Contains("overlap by") && Catch::Contains("too soft"));
  }
  {  // a kinetic-energy jump
    auto s = make_sim(1, 0);
    s->run();
    s->steps(100);
    s->check_health();
    for (std::size_t k = 0; k < s->state().bodies.size(); ++k)
      s->set_body_velocity(static_cast<Index>(k), Vec3(0, 0, 40), Vec3::Zero());
    const auto m = msg([&] { s->check_health(); });
    CHECK_THAT(m, Catch::Contains("kinetic energy rose") && Catch::Contains("step 100"));
  }
  {  // a quiet run passes every check
    auto s = make_sim(1, 0.05);
    CHECK(msg([&] { s->run(); }) == "no error");
  }
}
