// The AVX2 build of the hertz_mindlin plugin (granum_add_plugin ... ISA_VARIANTS avx2) gives the baseline build's
// results bit for bit (registry/plugin_isa.hpp: no FMA, the same IEEE operations in the same order), and the loader
// opens the build that GRANUM_ISA / set_isa() asks for. Where the CPU has no AVX2 the comparisons are skipped: this
// machine cannot run the variant.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sys/wait.h>
#include <optional>
#include <string>

#include "granum/registry/plugin_loader.hpp"
#include "granum/config/validate.hpp"
#include "unit/engine/engine_test_helpers.hpp"

using namespace granum;
namespace fs = std::filesystem;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_plugin_isa_cases {
namespace {

const fs::path kPluginDir = GRANUM_BUILD_PLUGIN_DIR;
const fs::path kHertzMindlin = kPluginDir / "granum_contact_hertz_mindlin.so";

// One registry + loader per ISA: the two builds register the same names, so they cannot share a registry.
struct Loaded {
  Registry registry;
  PluginLoader loader{registry};
  explicit Loaded(PluginIsa isa) {
    loader.set_isa(isa);
    loader.load(kHertzMindlin);
  }
  std::string origin() const { return registry.find(Kind::contact_model, "hertz_mindlin")->origin; }
  Owned<ContactModel> make(const std::string& name, const std::string& rolling) const {
    const RegistryEntry* e = registry.find(Kind::contact_model, name);
    REQUIRE(e != nullptr);
    Diagnostics diags;
    const ParamTable p = validate_table(toml::table{{"rolling", rolling}}, e->params, "contact", diags, nullptr);
    REQUIRE(diags.empty());
    return registry.make<ContactModel>(Kind::contact_model, name, p, BuildContext{});
  }
};

// Catch2 2 has no SKIP: say why in the log and pass.
void skip() { WARN("skipped: no AVX2 on this CPU, or the build made no ISA variants"); }

// plugin_isa_variant() returns the baseline file itself when there is no variant file.
bool have_variant() {
  return cpu_plugin_isa() == PluginIsa::avx2 && plugin_isa_variant(kHertzMindlin, PluginIsa::avx2) != kHertzMindlin;
}

void materials_and_pairs(MaterialTable& m, InteractionTable& t) {
  m.add(test::material("grain", 1.13e7, 0.22, 1370));
  m.add(test::material("steel", 7e10, 0.3, 7800));
  t = InteractionTable(2);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      t.set(a, b, "restitution", 0.4);
      t.set(a, b, "static_friction", a == b ? 0.3 : 0.5);
      t.set(a, b, "rolling_friction", a == b ? 0.3 : 0.1);
    }
}

// Contacts that reach every branch: sticking and sliding (the Coulomb and rolling caps), grain and wall contacts,
// both pairs, overlaps from grazing to deep, and a partial last block (1003 contacts).
std::vector<ContactInBlock> random_batch(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(-1, 1);
  std::vector<ContactIn> c(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& x = c[k];
    x.n = Vec3(u(rng), u(rng), u(rng)).normalized();
    x.overlap = 1e-5 * (1.02 + u(rng));
    x.v_rel = Vec3(u(rng), u(rng), u(rng)) * (k % 3 == 0 ? 1.0 : 0.01);
    x.omega_i = Vec3(u(rng), u(rng), u(rng)) * 20.0;
    x.omega_j = Vec3(u(rng), u(rng), u(rng)) * 20.0;
    x.r_i = 1.75e-3 * (1.2 + 0.2 * u(rng));
    x.wall = k % 4 == 1;
    x.r_j = x.wall ? 1e30 : 1.75e-3 * (1.2 + 0.2 * u(rng));
    x.r_eff = x.wall ? x.r_i : x.r_i * x.r_j / (x.r_i + x.r_j);
    x.m_eff = 1370 * 4.0 / 3.0 * kPi * x.r_eff * x.r_eff * x.r_eff;
    x.arm_i = x.r_i;
    x.arm_j = x.r_j;
    x.pair = x.wall ? 1 : 0;
  }
  return to_blocks(c);
}

// Ten steps of one batch through a model, history carried over; returns outputs and history of every step.
std::vector<Real> run_batch(const ContactModel& model, const std::vector<ContactInBlock>& in, std::size_t n) {
  const int hist = model.info().history_doubles;
  std::vector<Real> history(n * static_cast<std::size_t>(hist), 0.0), trace;
  std::vector<ContactOutBlock> out(in.size());
  for (int step = 0; step < 10; ++step) {
    std::memset(out.data(), 0, out.size() * sizeof(ContactOutBlock));
    ContactBatch b;
    b.in = in;
    b.out = out;
    b.count = n;
    b.history = history.data();
    b.history_stride = hist;
    model.compute(b, StepContext{5e-6, step * 5e-6, step});
    for (std::size_t k = 0; k < n; ++k) {
      const ContactOut o = b.output(k);
      for (int d = 0; d < 3; ++d) trace.insert(trace.end(), {o.force[d], o.torque_i[d], o.torque_j[d]});
      trace.insert(trace.end(), {o.fn, o.fn_elastic, o.energy});
    }
    trace.insert(trace.end(), history.begin(), history.end());
  }
  return trace;
}

bool same_bits(const std::vector<Real>& a, const std::vector<Real>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)) == 0;
}

// About 300 spheres thrown into a small drum (shell and plates steel) turned for 20 000 steps (0.1 s: they land and pile); the state's bytes.
std::vector<Real> drum_state(Owned<ContactModel> model) {
  SimulationSetup s;
  materials_and_pairs(s.materials, s.interactions);
  s.shapes = {test::sphere_class(1.75e-3, 0)};
  s.contact = std::move(model);
  DrumConfig dc;
  dc.inner_diameter = 0.05;
  dc.inner_length = 0.02;
  dc.center = Vec3(0, -0.01, 0);
  dc.plate_angle_deg = 90;
  dc.rpm = 30;
  dc.shell_material = dc.base_material = dc.cover_material = 1;
  s.walls.push_back(own<Wall>(std::make_unique<DrumWall>(dc)));
  s.integrator = own<Integrator>(std::make_unique<VelocityVerletIntegrator>());
  s.dt = 5e-6;
  s.gravity = Vec3(0, 0, -9.81);
  s.skin = 0.7e-3;
  Simulation sim(std::move(s));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<Real> u(-1, 1);
  for (int ix = -5; ix <= 5; ++ix)
    for (int iz = -5; iz <= 5; ++iz)
      for (int iy = 0; iy < 4; ++iy) {
        const Vec3 p(ix * 3.6e-3 + 1e-4 * u(rng), -0.0075 + iy * 3.6e-3, iz * 3.6e-3 + 1e-4 * u(rng));
        const Vec3 v = 0.2 * Vec3(u(rng), u(rng), u(rng));
        if (p.x() * p.x() + p.z() * p.z() < 0.021 * 0.021) sim.add_body(0, p, Quat::Identity(), v);
      }
  sim.steps(20000);
  const auto& b = sim.state().bodies;
  REQUIRE(b.size() > 250);
  REQUIRE(sim.n_contacts() > 100);      // the pile touches: the comparison covers grain-grain contacts
  REQUIRE(sim.n_wall_contacts() > 20);  // and the shell
  std::vector<Real> st;
  for (std::size_t k = 0; k < b.size(); ++k)
    for (int d = 0; d < 3; ++d) st.insert(st.end(), {b.x[k][d], b.v[k][d], b.omega[k][d]});
  return st;
}

// Sets an environment variable for one scope.
struct ScopedEnv {
  std::string name;
  std::optional<std::string> old;
  ScopedEnv(const char* n, const char* v) : name(n) {
    if (const char* o = std::getenv(n)) old = o;
    ::setenv(n, v, 1);
  }
  ~ScopedEnv() {
    if (old) ::setenv(name.c_str(), old->c_str(), 1);
    else ::unsetenv(name.c_str());
  }
};

}  // namespace

TEST_CASE("the loader opens the build of a plugin that the ISA asks for", "[loader][isa]") {
  Loaded base(PluginIsa::baseline);
  CHECK(fs::path(base.origin()) == kHertzMindlin);
#if GRANUM_ISA_VARIANTS_BUILT
  REQUIRE(fs::exists(kPluginDir / "isa-avx2" / kHertzMindlin.filename()));  // the build was asked to make it
#endif
  if (!have_variant()) return skip();
  Loaded avx2(PluginIsa::avx2);
  CHECK(fs::path(avx2.origin()) == kPluginDir / "isa-avx2" / kHertzMindlin.filename());
  // A plugin without a variant loads its one build under either ISA.
  const fs::path linear = kPluginDir / "granum_contact_linear_coulomb.so";
  CHECK(plugin_isa_variant(linear, PluginIsa::avx2) == linear);
}

TEST_CASE("GRANUM_ISA chooses the build, and a bad value is refused with the accepted ones", "[loader][isa]") {
  {
    ScopedEnv env("GRANUM_ISA", "baseline");
    CHECK(requested_plugin_isa() == PluginIsa::baseline);
  }
  {
    ScopedEnv env("GRANUM_ISA", "auto");
    CHECK(requested_plugin_isa() == cpu_plugin_isa());
  }
  {
    ScopedEnv env("GRANUM_ISA", "avx512");
    Registry reg;
    PluginLoader loader(reg);
    try {
      loader.load(kHertzMindlin);
      FAIL("GRANUM_ISA=avx512 was accepted");
    } catch (const PluginError& e) {
      CHECK(std::string(e.what()).find("expected auto") != std::string::npos);
      CHECK(std::string(e.what()).find("baseline or avx2") != std::string::npos);
    }
    CHECK(reg.size() == 0);
  }
  if (cpu_plugin_isa() == PluginIsa::avx2) {
    ScopedEnv env("GRANUM_ISA", "avx2");
    CHECK(requested_plugin_isa() == PluginIsa::avx2);
  }
}

TEST_CASE("granum refuses a bad GRANUM_ISA before it does anything, with exit code 2", "[loader][isa][cli]") {
  const fs::path log = fs::temp_directory_path() / "granum_isa_cli.txt";
  const std::string cmd = std::string("GRANUM_ISA=sse9 \"") + GRANUM_EXE + "\" plugins > \"" + log.string() + "\" 2>&1";
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  std::ifstream f(log);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  CHECK(text.find("GRANUM_ISA='sse9': expected auto") != std::string::npos);
  CHECK(text.find("contact (") == std::string::npos);  // nothing listed
  fs::remove(log);
}

TEST_CASE("the AVX2 build of hertz_mindlin computes the baseline's bits, contact by contact", "[loader][isa]") {
  if (!have_variant()) return skip();
  Loaded base(PluginIsa::baseline), avx2(PluginIsa::avx2);
  MaterialTable m;
  InteractionTable t;
  materials_and_pairs(m, t);
  const std::size_t n = 1003;
  const auto in = random_batch(n, 42);
  for (const char* rolling : {"cdt", "epsd", "none"}) {
    INFO("rolling = " << rolling);
    auto a = base.make("hertz_mindlin", rolling), b = avx2.make("hertz_mindlin", rolling);
    a->prepare(m, t);
    b->prepare(m, t);
    const auto ta = run_batch(*a, in, n), tb = run_batch(*b, in, n);
    bool any_nonzero = false;
    for (Real v : ta) any_nonzero = any_nonzero || v != 0;
    REQUIRE(any_nonzero);
    CHECK(same_bits(ta, tb));
  }
}

TEST_CASE("a drum turned with the AVX2 build ends in the baseline's state bit for bit", "[loader][isa]") {
  if (!have_variant()) return skip();
  Loaded base(PluginIsa::baseline), avx2(PluginIsa::avx2);
  const auto sa = drum_state(base.make("hertz_mindlin", "cdt"));
  const auto sb = drum_state(avx2.make("hertz_mindlin", "cdt"));
  CHECK(same_bits(sa, sb));
}

}  // namespace test_plugin_isa_cases
