// The `motion = {...}` table: schema and reader (kept apart from motion.cpp so that code which only moves walls
// does not pull in the parameter machinery).
#include <cmath>

#include "granum/api/motion.hpp"

namespace granum {

ParamSpec motion_param_spec() {
  return ParamSpec::table(
             "motion", "Rigid motion of the wall",
             {ParamSpec::string("type", "none, rotation (about axis through center) or translation")
                  .one_of({"none", "rotation", "translation"})
                  .def("none"),
              ParamSpec::real("rpm", "1/min", "Rotation rate, revolutions per minute (right-handed about axis)").opt(),
              ParamSpec::real("angular_velocity", "rad/s", "Rotation rate in rad/s (instead of rpm)").opt(),
              ParamSpec::vec3("axis", "", "Rotation axis (normalised)").def(ParamValue(Vec3(0, 0, 1))),
              ParamSpec::vec3("center", "m", "A point on the rotation axis").def(ParamValue(Vec3(0, 0, 0))),
              ParamSpec::vec3("velocity", "m/s", "Translation velocity").def(ParamValue(Vec3(0, 0, 0))),
              ParamSpec::real("start_time", "s", "The wall is at rest before this time").non_negative().def(
                  ParamValue(Real(0)))})
      .opt();  // absent: the validator fills the fields' defaults (type = "none")
}

Motion parse_motion(const ParamTable& t) {
  Motion m;
  const std::string& type = t.string("type");
  m.start_time = t.real("start_time");
  if (type == "rotation") {
    m.type = Motion::Type::rotation;
    const bool has_rpm = t.has("rpm"), has_w = t.has("angular_velocity");
    if (has_rpm == has_w) t.fail(has_rpm ? "angular_velocity" : "type", "a rotation needs exactly one of rpm and angular_velocity");
    m.omega = has_rpm ? t.real("rpm") * 2.0 * kPi / 60.0 : t.real("angular_velocity");
    const Vec3 a = t.vec3("axis");
    if (!(a.norm() > 0)) t.fail("axis", "axis must be non-zero");
    m.axis = a.normalized();
    m.center = t.vec3("center");
  } else if (type == "translation") {
    m.type = Motion::Type::translation;
    m.velocity = t.vec3("velocity");
  }
  return m;
}

}  // namespace granum
