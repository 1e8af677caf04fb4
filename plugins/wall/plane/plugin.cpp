// wall/plane: infinite or finite (rectangle) plane with optional rigid motion.
#include <memory>

#include "granum/api/motion.hpp"
#include "granum/walls/plane_wall.hpp"
#include "granum/plugin.hpp"

namespace {

using namespace granum;

std::unique_ptr<Wall> make(const ParamTable& p, const BuildContext& ctx) {
  PlaneConfig c;
  c.point = p.vec3("point");
  c.normal = p.vec3("normal");
  if (!(c.normal.norm() > 0)) p.fail("normal", "normal must be non-zero");
  c.u_axis = p.vec3("u_axis");
  c.half_u = p.real("half_size_u");
  c.half_v = p.real("half_size_v");
  if ((c.half_u > 0) != (c.half_v > 0)) p.fail("half_size_u", "a finite plane needs both half sizes > 0");
  const std::string& m = p.string("material");
  c.material = ctx.materials ? ctx.materials->id(m) : -1;
  if (c.material < 0) p.fail("material", "unknown material '" + m + "'");
  if (p.has("motion")) c.motion = parse_motion(p.table("motion"));
  if (c.motion.type == Motion::Type::rotation && c.half_u <= 0)
    p.fail("motion", "a rotating plane must be finite (give half_size_u and half_size_v)");
  return std::make_unique<PlaneWall>(c);
}

void register_all(Registrar& r) {
  r.add_wall("plane", &make, "Plane wall (infinite or a finite rectangle) with optional rotation/translation",
             {ParamSpec::vec3("point", "m", "A point on the plane (the rectangle's centre)").def(ParamValue(Vec3(0, 0, 0))),
              ParamSpec::vec3("normal", "", "Normal pointing to the particles' side").def(ParamValue(Vec3(0, 0, 1))),
              ParamSpec::vec3("u_axis", "", "In-plane axis of the rectangle (zero: any)").def(ParamValue(Vec3(0, 0, 0))),
              ParamSpec::real("half_size_u", "m", "Half size along u (0: infinite plane)").non_negative().def(
                  ParamValue(Real(0))),
              ParamSpec::real("half_size_v", "m", "Half size along v = normal x u (0: infinite)").non_negative().def(
                  ParamValue(Real(0))),
              ParamSpec::string("material", "Material of the plane"), motion_param_spec()});
}

}  // namespace

GRANUM_PLUGIN(register_all, "granum_wall_plane", "0.1.0", "Plane wall")
