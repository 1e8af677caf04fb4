// wall/drum: the analytic rotating drum (granum/walls/drum_wall.hpp documents the frame and the contacts).
#include <memory>

#include "granum/walls/drum_wall.hpp"
#include "granum/plugin.hpp"

namespace {

using namespace granum;

Index material_id(const ParamTable& p, const BuildContext& ctx, const std::string& key, const std::string& name) {
  if (!ctx.materials) p.fail(key, "no material table");
  const Index id = ctx.materials->id(name);
  if (id < 0) p.fail(key, "unknown material '" + name + "'");
  return id;
}

std::unique_ptr<Wall> make(const ParamTable& p, const BuildContext& ctx) {
  DrumConfig c;
  c.inner_diameter = p.real("inner_diameter");
  c.inner_length = p.real("inner_length");
  c.center = p.vec3("center");
  c.plate_angle_deg = p.real("plate_angle_deg");
  c.rpm = p.real("rpm");
  c.clockwise = p.string("direction") == "cw";
  c.start_time = p.real("start_time");
  c.caps_rotate = p.boolean("caps_rotate");
  c.mesh_segments = static_cast<int>(p.integer("mesh_segments"));
  const std::string& shell = p.string("shell_material");
  c.shell_material = material_id(p, ctx, "shell_material", shell);
  const std::string& base = p.string("base_material");
  const std::string& cover = p.string("cover_material");
  c.base_material = material_id(p, ctx, "base_material", base.empty() ? shell : base);
  c.cover_material = material_id(p, ctx, "cover_material", cover.empty() ? shell : cover);
  return std::make_unique<DrumWall>(c);
}

void register_all(Registrar& r) {
  r.add_wall(
      "drum", &make,
      "Analytic rotating drum: cylinder shell + base (at `center`) + cover, each with its own material. Axis "
      "a = (0, sin(alpha), cos(alpha)), alpha = plate_angle_deg: 90 = horizontal along +y, 45 = raised with the base "
      "below the cover.",
      {ParamSpec::real("inner_diameter", "m", "Inner diameter of the shell").positive().def(ParamValue(Real(0.15))),
       ParamSpec::real("inner_length", "m", "Inner length between base and cover").positive().def(ParamValue(Real(0.05))),
       ParamSpec::vec3("center", "m", "Centre of the base disc").def(ParamValue(Vec3(0, 0, 0))),
       ParamSpec::real("plate_angle_deg", "deg", "Plate angle alpha (90: axis horizontal; 0: axis vertical)")
           .range(0, 90)
           .def(ParamValue(Real(90))),
       ParamSpec::real("rpm", "1/min", "Rotation rate").non_negative().def(ParamValue(Real(0))),
       ParamSpec::string("direction", "Sense about the axis (base -> cover): ccw (right-handed) or cw")
           .one_of({"ccw", "cw"})
           .def("ccw"),
       ParamSpec::real("start_time", "s", "The drum is at rest before this time (settling)").non_negative().def(
           ParamValue(Real(0))),
       ParamSpec::boolean("caps_rotate", "Base and cover turn with the shell").def(ParamValue(true)),
       ParamSpec::string("shell_material", "Material of the cylindrical shell"),
       ParamSpec::string("base_material", "Material of the base (default: shell_material)").def(""),
       ParamSpec::string("cover_material", "Material of the cover (default: shell_material)").def(""),
       ParamSpec::integer("mesh_segments", "Facets around the circumference in pictures").def(72)});
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_wall_drum", "0.1.0", "Analytic rotating drum with end caps")
