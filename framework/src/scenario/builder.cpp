#include "granum/scenario/builder.hpp"

#include <fmt/format.h>

#include <set>

#include "granum/engine/composite_contact_model.hpp"
#include "granum/engine/simulation.hpp"
#include "granum/geometry/shape_template.hpp"

namespace granum {

namespace {

template <class I>
Owned<I> make_instance(Runtime& rt, Kind kind, const Instance& in, BuildContext ctx, Diagnostics& diags) {
  ctx.name = in.name;
  try {
    return rt.registry().make<I>(kind, in.type, in.params, ctx);
  } catch (const ConfigError& e) {
    diags.append(e.diagnostics());
  } catch (const PluginError& e) {
    diags.error(in.where, in.section + "." + in.name, e.what());
  } catch (const std::exception& e) {
    diags.error(in.where, in.section + "." + in.name, std::string("cannot build: ") + e.what());
  }
  return nullptr;
}

}  // namespace

BuiltScenario build_scenario(Scenario& sc, Runtime& rt, spdlog::logger* log) {
  Diagnostics diags;
  BuiltScenario b;
  BuildContext ctx;
  ctx.scenario_dir = sc.dir;
  ctx.share_dir = rt.share_dir;
  ctx.materials = &sc.materials;
  ctx.seed = static_cast<std::uint64_t>(sc.simulation.integer("seed"));
  ctx.log = log;

  // Contact: the preset itself, or the slots composed (one batch pass per slot).
  if (sc.contact_type == "composite") {
    try {
      auto comp = std::make_unique<CompositeContactModel>();
      for (std::size_t k = 0; k < sc.contact_models.size(); ++k)
        comp->add(std::move(sc.contact_models[k]), "contact." + sc.contact[k].name);
      comp->validate();
      b.contact = own<ContactModel>(std::move(comp));
    } catch (const ConfigError& e) {
      diags.append(e.diagnostics());
    } catch (const std::exception& e) {
      diags.error(sc.contact.empty() ? SourceLocation{sc.file.string(), 0, 0} : sc.contact.front().where, "contact",
                  e.what());
    }
  } else if (!sc.contact_models.empty()) {
    b.contact = std::move(sc.contact_models.front());
  }
  sc.contact_models.clear();

  // Shapes: classes from the generator, each recentred on its COM/principal axes with union mass properties.
  std::set<Index> particle_materials;
  for (const auto& in : sc.shapes) {
    auto gen = make_instance<ShapeGenerator>(rt, Kind::shape, in, ctx, diags);
    if (!gen) continue;
    Index mat = -1;
    if (in.params.has("material")) {
      const auto& name = in.params.string("material");
      mat = sc.materials.id(name);
      if (mat < 0) {
        diags.error(in.params.where("material"), in.params.key_path("material"),
                    "unknown material \"" + name + "\"",
                    {"known materials: " + fmt::format("{}", fmt::join(sc.materials.names(), ", "))});
        continue;
      }
    } else {
      diags.error(in.where, "shapes." + in.name + ".material", "the shape's schema must declare `material`");
      continue;
    }
    particle_materials.insert(mat);
    try {
      for (auto& cls : gen->classes()) {
        ShapeLibraryEntry e;
        e.generator = in.name;
        e.label = cls.label;
        e.material = mat;
        e.fraction = cls.fraction;
        e.shape = make_shape_template(cls.shape.offsets, cls.shape.radii, sc.materials[mat].density);
        e.mass = e.shape.mass_properties.mass;
        e.volume = e.shape.mass_properties.volume;
        e.inertia = e.shape.mass_properties.principal_moments;
        b.shapes.push_back(std::move(e));
      }
    } catch (const ConfigError& e) {
      diags.append(e.diagnostics());
    } catch (const std::exception& e) {
      diags.error(in.where, "shapes." + in.name, std::string("cannot build the shape: ") + e.what());
    }
  }

  std::set<Index> wall_materials;
  for (const auto& in : sc.walls) {
    auto w = make_instance<Wall>(rt, Kind::wall, in, ctx, diags);
    if (!w) continue;
    for (const auto& p : w->parts()) wall_materials.insert(p.material);
    b.walls.push_back(std::move(w));
    b.wall_names.push_back(in.name);
  }
  if (sc.integrator.entry) b.integrator = make_instance<Integrator>(rt, Kind::integrator, sc.integrator, ctx, diags);
  for (const auto& in : sc.inserters) {
    if (auto x = make_instance<Inserter>(rt, Kind::inserter, in, ctx, diags)) {
      b.inserters.push_back(std::move(x));
      b.inserter_names.push_back(in.name);
    }
  }
  for (const auto& in : sc.observers) {
    if (auto x = make_instance<Observer>(rt, Kind::observer, in, ctx, diags)) {
      b.observers.push_back(std::move(x));
      b.observer_names.push_back(in.name);
    }
  }

  // Every pair that can touch needs its interaction parameters (unless the model's defaults cover them).
  if (b.contact) {
    const ParamSchema info_params = b.contact->info().pair_params;
    auto check_pair = [&](Index a, Index c) {
      for (const auto& s : info_params) {
        if (!sc.interactions.has(a, c, s.name)) {
          diags.error({sc.file.string(), 0, 0},
                      fmt::format("interactions.\"{}-{}\".{}", sc.materials[a].name, sc.materials[c].name, s.name),
                      fmt::format("missing interaction parameter '{}' for materials {} and {}, which can touch",
                                  s.name, sc.materials[a].name, sc.materials[c].name),
                      {s.doc});
          return;
        }
      }
    };
    for (Index a : particle_materials) {
      for (Index c : particle_materials) check_pair(a, c);
      for (Index c : wall_materials)
        if (c >= 0) check_pair(a, c);
    }
    try {
      b.contact->prepare(sc.materials, sc.interactions);
    } catch (const ConfigError& e) {
      diags.append(e.diagnostics());
    } catch (const std::exception& e) {
      diags.error({sc.file.string(), 0, 0}, "contact", e.what());
    }
  }
  if (b.shapes.empty() && diags.empty() && !sc.inserters.empty()) {
    diags.error({sc.file.string(), 0, 0}, "shapes", "inserters need at least one [shapes.NAME] entry");
  }
  diags.throw_if_any();
  return b;
}

SimulationSetup make_simulation_setup(const Scenario& sc, BuiltScenario& built) {
  SimulationSetup setup;
  setup.materials = sc.materials;
  setup.interactions = sc.interactions;
  setup.shapes = std::move(built.shapes);
  setup.contact = std::move(built.contact);
  setup.walls = std::move(built.walls);
  setup.wall_names = std::move(built.wall_names);
  setup.integrator = std::move(built.integrator);
  setup.observers = std::move(built.observers);
  setup.observer_names = std::move(built.observer_names);
  setup.inserters = std::move(built.inserters);
  setup.inserter_names = std::move(built.inserter_names);
  if (sc.dt.rayleigh) {
    setup.dt_rayleigh_fraction = sc.dt.value;
  } else {
    setup.dt = sc.dt.value;
  }
  setup.duration = sc.run_duration();
  setup.stop_when_observed = sc.duration.automatic;
  setup.gravity = sc.simulation.vec3("gravity");
  setup.seed = static_cast<std::uint64_t>(sc.simulation.integer("seed"));
  setup.threads = static_cast<int>(sc.simulation.integer("threads"));
  setup.skin = sc.simulation.real("skin");
  setup.cell_size = sc.simulation.real("cell_size");
  setup.reorder_every = static_cast<int>(sc.simulation.integer("reorder_every"));
  setup.progress_interval_s = sc.simulation.real("progress_interval");
  setup.checks.every = sc.checks.integer("every");
  setup.checks.max_overlap_fraction = sc.checks.real("max_overlap_fraction");
  setup.checks.energy_jump = sc.checks.real("energy_jump");
  setup.checks.domain_margin = sc.checks.real("domain_margin");
  setup.checkpoint_interval = sc.checkpoint.real("interval");
  return setup;
}


}  // namespace granum
