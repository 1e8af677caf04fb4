// wall/stl: triangle-mesh wall from an STL file (ASCII or binary) with optional rigid motion.
#include <memory>

#include "granum/api/motion.hpp"
#include "granum/walls/stl_wall.hpp"
#include "granum/plugin.hpp"

namespace {

using namespace granum;

std::unique_ptr<Wall> make(const ParamTable& p, const BuildContext& ctx) {
  std::filesystem::path file = p.string("file");
  if (file.is_relative()) file = ctx.scenario_dir / file;
  StlTriangles mesh;
  try {
    mesh = read_stl_file(file, p.real("scale"));
  } catch (const ConfigError& e) {
    p.fail("file", e.what());
  }
  const Vec3 off = p.vec3("offset");
  for (auto& v : mesh.vertices) v += off;
  const std::string& m = p.string("material");
  const Index mat = ctx.materials ? ctx.materials->id(m) : -1;
  if (mat < 0) p.fail("material", "unknown material '" + m + "'");
  Motion motion;
  if (p.has("motion")) motion = parse_motion(p.table("motion"));
  return std::make_unique<StlWall>(std::move(mesh), mat, motion, ctx.name.empty() ? "mesh" : ctx.name);
}

void register_all(Registrar& r) {
  r.add_wall("stl", &make,
             "Triangle-mesh wall from an STL file; face/edge/vertex contacts counted once per mesh feature",
             {ParamSpec::string("file", "STL file (relative to the scenario directory)"),
              ParamSpec::real("scale", "", "Coordinate scale factor (0.001 for a file in mm)").positive().def(
                  ParamValue(Real(1))),
              ParamSpec::vec3("offset", "m", "Translation applied after scaling").def(ParamValue(Vec3(0, 0, 0))),
              ParamSpec::string("material", "Material of the mesh"), motion_param_spec()});
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_wall_stl", "0.1.0", "Triangle-mesh (STL) wall")
