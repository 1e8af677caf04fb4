#pragma once
// Shared set-up for the engine verification tests: everything is built directly in C++ (no registry, no plugins).
#include <memory>
#include <string>
#include <vector>

#include "granum/integrators/euler_integrator.hpp"
#include "granum/integrators/velocity_verlet_integrator.hpp"
#include "granum/kernels/rigid_rotation.hpp"
#include "granum/engine/composite_contact_model.hpp"
#include "granum/engine/simulation.hpp"
#include "granum/walls/drum_wall.hpp"
#include "granum/walls/plane_wall.hpp"
#include "granum/kernels/batched_contact_model.hpp"
#include "granum/laws/normal_hertz.hpp"
#include "granum/laws/rolling.hpp"
#include "granum/laws/tangential_mindlin.hpp"

namespace granum::test {

using HMNone = kernels::Compose<kernels::HertzNormal, kernels::MindlinNoSlip, kernels::RollingNone>;
using HMCdt = kernels::Compose<kernels::HertzNormal, kernels::MindlinNoSlip, kernels::RollingCdt>;
using HMEpsd = kernels::Compose<kernels::HertzNormal, kernels::MindlinNoSlip, kernels::RollingEpsd>;

inline Material material(const std::string& name, Real G, Real nu, Real rho) {
  Material m;
  m.name = name;
  m.shear_modulus = G;
  m.poisson_ratio = nu;
  m.density = rho;
  return m;
}

// G from Young's modulus.
inline Real shear_from_E(Real E, Real nu) { return E / (2.0 * (1.0 + nu)); }

inline ShapeLibraryEntry sphere_class(Real r, Index material, const std::string& gen = "spheres") {
  ShapeLibraryEntry e;
  e.generator = gen;
  e.label = "sphere";
  e.material = material;
  e.shape.offsets = {Vec3::Zero()};
  e.shape.radii = {r};
  return e;
}

inline ShapeLibraryEntry clump_class(std::vector<Vec3> centres, std::vector<Real> radii, Index material,
                                     const std::string& gen = "clumps") {
  ShapeLibraryEntry e;
  e.generator = gen;
  e.label = "clump";
  e.material = material;
  e.shape.offsets = std::move(centres);
  e.shape.radii = std::move(radii);
  return e;
}

template <class Law>
Owned<ContactModel> model(Law law = Law{}) {
  return own<ContactModel>(std::make_unique<kernels::BatchedContactModel<Law>>(std::move(law)));
}

inline Owned<Integrator> verlet() { return own<Integrator>(std::make_unique<VelocityVerletIntegrator>()); }
inline Owned<Integrator> euler() { return own<Integrator>(std::make_unique<EulerIntegrator>()); }

inline Owned<Wall> plane(Vec3 point, Vec3 normal, Index material, Motion motion = {}) {
  PlaneConfig c;
  c.point = point;
  c.normal = normal;
  c.material = material;
  c.motion = motion;
  return own<Wall>(std::make_unique<PlaneWall>(c));
}

inline void set_pair(InteractionTable& t, Index a, Index b, Real e, Real mu, Real mur = 0) {
  t.set(a, b, "restitution", e);
  t.set(a, b, "static_friction", mu);
  t.set(a, b, "rolling_friction", mur);
}

// A sphere of radius r (material "p": G, nu, rho) below a ceiling of its own material (the plane z = 0, normal -z),
// at rest with its centre at z = -(r - overlap), under gravity -z; the contact: normal/hertz + the cohesion law +
// tangential/mindlin_no_slip (restitution e, friction 0.3, the pair's cohesion parameter `key` = value); velocity
// Verlet at 0.1 of the Rayleigh time. The cohesion tests hang it from the ceiling.
template <class CohesionLaw>
std::unique_ptr<Simulation> sphere_below_ceiling(Real r, Real G, Real nu, Real rho, Real e, const std::string& key,
                                                 Real value, Real overlap) {
  SimulationSetup s;
  s.integrator = verlet();
  const Index mp = s.materials.add(material("p", G, nu, rho));
  s.interactions = InteractionTable(1);
  set_pair(s.interactions, 0, 0, e, 0.3);
  s.interactions.set(0, 0, key, value);
  s.shapes = {sphere_class(r, mp)};
  auto c = std::make_unique<CompositeContactModel>();
  c->add(model(kernels::HertzNormal{}));
  c->add(model(CohesionLaw{}));
  c->add(model(kernels::MindlinNoSlip{}));
  s.contact = own<ContactModel>(std::move(c));
  s.gravity = Vec3(0, 0, -9.81);
  s.dt_rayleigh_fraction = 0.1;
  s.walls.push_back(plane(Vec3::Zero(), -Vec3::UnitZ(), mp));
  auto sim = std::make_unique<Simulation>(std::move(s));
  sim->add_body(0, Vec3(0, 0, -(r - overlap)), Quat::Identity(), Vec3::Zero());
  return sim;
}

}  // namespace granum::test
