#pragma once
// The particle state, owned by the core as arrays per quantity (structure of arrays). Every particle is a rigid
// body made of one or more spheres; a plain sphere is a one-sphere body. Sphere world positions are rebuilt from
// (x, q) and the body-frame offsets after every position update.
#include <vector>

#include "granum/core/types.hpp"

namespace granum {

struct BodyArrays {
  std::vector<Vec3> x;        // centre of mass, world, m
  std::vector<Vec3> v;        // velocity, m/s
  std::vector<Quat> q;        // orientation: body (principal) frame -> world
  std::vector<Vec3> L;        // angular momentum about the COM, world frame, kg m^2/s
  std::vector<Vec3> omega;    // angular velocity, world frame, rad/s (derived from L)
  std::vector<Vec3> force;    // total force this step, N
  std::vector<Vec3> torque;   // total torque about the COM this step, world, N m
  std::vector<Real> mass;     // kg
  std::vector<Vec3> inertia;  // principal moments (body frame), kg m^2
  std::vector<Index> shape;   // shape class id (ShapeLibrary index)
  std::vector<Index> first_sphere;  // spheres of body b: [first_sphere[b], first_sphere[b] + n_spheres[b])
  std::vector<Index> n_spheres;
  // Identity: the body's number in the order bodies were added (0, 1, ...). The engine may renumber the arrays
  // (spatial sorting at neighbour rebuilds, SimulationSetup::reorder_every); a body keeps its id.
  std::vector<Index> id;
  std::size_t size() const { return x.size(); }
  // f(array) for every per-body array above, in this order: the one list that the checkpoint and the engine's
  // renumbering walk (a field added here is saved and renumbered with the others).
  template <class F>
  void for_each_array(F&& f) {
    f(x), f(v), f(q), f(L), f(omega), f(force), f(torque), f(mass), f(inertia), f(shape), f(first_sphere),
        f(n_spheres), f(id);
  }
  template <class F>
  void for_each_array(F&& f) const {
    const_cast<BodyArrays&>(*this).for_each_array([&](const auto& a) { f(a); });
  }
};

struct SphereArrays {
  std::vector<Vec3> x;        // centre, world, m
  std::vector<Vec3> offset;   // centre in the body frame, m
  std::vector<Real> radius;   // m
  std::vector<Index> body;    // owning body
  std::vector<Index> material;
  std::size_t size() const { return x.size(); }
  template <class F>  // as BodyArrays::for_each_array
  void for_each_array(F&& f) {
    f(x), f(offset), f(radius), f(body), f(material);
  }
  template <class F>
  void for_each_array(F&& f) const {
    const_cast<SphereArrays&>(*this).for_each_array([&](const auto& a) { f(a); });
  }
};

struct ParticleState {
  BodyArrays bodies;
  SphereArrays spheres;
};

}  // namespace granum
