// observer/vtk: VTK XML output that ParaView opens (granum/output/vtk_writer.hpp): every `interval` seconds the
// spheres as an UnstructuredGrid (vtk/particles_NNNNNN.vtu: centres, radius, body_id, velocity and angular
// velocity of the sphere's material point, contact_count, the body's orientation, material, the contact force on the
// sphere), optionally the contact network (vtk/contacts_NNNNNN.vtp: a line per contact), and the walls as PolyData
// (vtk/walls_NNNNNN.vtp, cell array `part`: 0 shell, 1 base, 2 cover for a drum), indexed by the time series
// simulation.pvd in the run folder
// (rewritten after each frame, so an interrupted run still opens). Every file is written atomically.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>

#include "granum/output/vtk_writer.hpp"
#include "granum/plugin.hpp"
#include "granum/settings_schema.hpp"

namespace {

using namespace granum;
namespace fs = std::filesystem;

struct Settings {
  Real interval = 0.1;
  std::string directory, pvd;
  bool walls = true, contacts = false;
};

// Each parameter declared once, bound to the field it fills.
const SettingsSchema<Settings>& settings_schema() {
  static const auto s =
      SettingsSchema<Settings>()
          .field(&Settings::interval, ParamSpec::real("interval", "s", "Simulated time between frames").positive().def(0.1))
          .field(&Settings::directory, ParamSpec::string("directory", "Folder for the frames, inside the run folder").def("vtk"))
          .field(&Settings::pvd, ParamSpec::string("pvd", "Name of the time-series file in the run folder").def("simulation.pvd"))
          .field(&Settings::walls, ParamSpec::boolean("walls", "Also write the wall meshes").def(true))
          .field(&Settings::contacts,
                 ParamSpec::boolean("contacts", "Also write the contact network (force chains): a line per contact")
                     .def(false));
  return s;
}

class VtkObserver final : public Observer {
 public:
  VtkObserver(const Settings& s, const BuildContext& ctx)
      : name_(ctx.name), log_(ctx.log), interval_(s.interval), dir_(s.directory), pvd_name_(s.pvd), walls_(s.walls),
        contacts_(s.contacts) {}
  long long every(Real dt) const override { return std::max<long long>(1, std::llround(interval_ / dt)); }
  void on_start(const SimView& v) override {
    if (v.output_dir.empty()) return;
    fs::create_directories(v.output_dir / dir_);
    pvd_ = std::make_unique<PvdCollection>(v.output_dir / pvd_name_);
    write(v);
  }
  void on_step(const SimView& v) override {
    if (pvd_) write(v);
  }
  void on_finish(const SimView& v) override {
    if (pvd_ && v.step != last_step_) write(v);
    if (pvd_ && log_) log_->info("observers.{}: {} frames in {} ({})", name_, frames_, (v.output_dir / dir_).string(), pvd_->path().string());
  }
  std::map<std::string, Real> results() const override { return {{"frames", static_cast<Real>(frames_)}}; }
  void save_state(ByteWriter& w) const override {
    w.put(frames_);
    w.put(last_step_);
    w.put(pvd_ != nullptr);
    if (pvd_) pvd_->save_state(w);
  }
  void load_state(ByteReader& r, const SimView& v) override {
    r.get(frames_);
    r.get(last_step_);
    if (r.get<bool>()) {
      // A restart may write into another folder than the killed run did: the frames folder is made again.
      if (!v.output_dir.empty()) fs::create_directories(v.output_dir / dir_);
      pvd_ = std::make_unique<PvdCollection>(v.output_dir / pvd_name_);
      pvd_->load_state(r);
    }
  }

 private:
  void write(const SimView& v) {
    last_step_ = v.step;
    const auto& sp = v.state->spheres;
    const auto& b = v.state->bodies;
    vel_.resize(sp.size());
    omega_.resize(sp.size());
    bid_.resize(sp.size());
    q_.resize(sp.size());
    for (std::size_t s = 0; s < sp.size(); ++s) {
      const auto k = static_cast<std::size_t>(sp.body[s]);
      // the body's id, not its index: the engine may renumber the arrays between frames (reorder_every)
      bid_[s] = k < b.id.size() ? b.id[k] : sp.body[s];
      omega_[s] = b.omega[k];
      q_[s] = b.q[k];
      vel_[s] = b.v[k] + b.omega[k].cross(sp.x[s] - b.x[k]);
    }
    ParticleFrameView f;
    f.centres = sp.x;
    f.radii = sp.radius;
    f.body_id = bid_;
    f.velocity = vel_;
    f.angular_velocity = omega_;
    if (v.contact_count && v.contact_count->size() == sp.size()) {
      cc_.assign(v.contact_count->begin(), v.contact_count->end());
      f.contact_count = cc_;
    }
    f.orientation = q_;
    f.material = sp.material;
    // The contact force on each sphere and, if asked, the network: from the touching contacts of the last step.
    force_.assign(sp.size(), Vec3::Zero());
    lines_.clear();
    if (v.contacts) {
      for (const ContactRecord& c : v.contacts()) {
        const auto i = static_cast<std::size_t>(c.i);
        force_[i] += c.force;
        ContactLine l;
        l.a = sp.x[i];
        l.force = c.force;
        l.normal_force = c.force.dot(c.normal);
        if (c.j >= 0) {
          force_[static_cast<std::size_t>(c.j)] -= c.force;
          l.b = sp.x[static_cast<std::size_t>(c.j)];
        } else {
          l.b = sp.x[i] - (sp.radius[i] - 0.5 * c.overlap) * c.normal;  // the contact point on the wall
          l.wall = true;
        }
        if (contacts_) lines_.push_back(l);
      }
    }
    f.force = force_;
    const std::string stem = fmt::format("{:06d}", frames_);
    const fs::path pf = fs::path(dir_) / ("particles_" + stem + ".vtu");
    write_vtu_particles(v.output_dir / pf, f);
    pvd_->add(v.time, pf, 0);
    if (contacts_) {
      const fs::path pc = fs::path(dir_) / ("contacts_" + stem + ".vtp");
      write_vtp_contacts(v.output_dir / pc, lines_);
      pvd_->add(v.time, pc, 2);
    }
    if (walls_ && v.walls && !v.walls->empty()) {
      TriangleMesh m;
      std::vector<Index> part;
      for (const Wall* w : *v.walls) {
        const WallMesh wm = w->mesh();
        const auto off = static_cast<Index>(m.vertices.size());
        m.vertices.insert(m.vertices.end(), wm.vertices.begin(), wm.vertices.end());
        for (std::size_t t = 0; t < wm.triangles.size(); ++t) {
          const auto& tri = wm.triangles[t];
          m.triangles.push_back({tri[0] + off, tri[1] + off, tri[2] + off});
          part.push_back(t < wm.part.size() ? wm.part[t] : 0);
        }
      }
      const fs::path pw = fs::path(dir_) / ("walls_" + stem + ".vtp");
      write_vtp_mesh(v.output_dir / pw, m, part);
      pvd_->add(v.time, pw, 1);
    }
    ++frames_;
  }

  std::string name_;
  spdlog::logger* log_;
  Real interval_ = 0.1;
  std::string dir_, pvd_name_;
  bool walls_ = true, contacts_ = false;
  std::unique_ptr<PvdCollection> pvd_;
  int frames_ = 0;
  long long last_step_ = -1;
  std::vector<Vec3> vel_, omega_, force_;
  std::vector<Quat> q_;
  std::vector<Index> cc_, bid_;
  std::vector<ContactLine> lines_;
};

std::unique_ptr<Observer> make(const ParamTable& p, const BuildContext& ctx) {
  return std::make_unique<VtkObserver>(settings_schema().read(p), ctx);
}

void register_all(Registrar& r) {
  r.add_observer("vtk", &make,
                 "ParaView output: spheres (.vtu: radius, body_id, velocity, angular_velocity, contact_count, "
                 "orientation, material, force), the contact network (.vtp lines, optional) and wall meshes (.vtp, "
                 "cell array part) every `interval`, with a .pvd time series",
                 settings_schema().specs());
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_observer_vtk", "0.1.0", "VTK XML particles and walls with a .pvd time series")
