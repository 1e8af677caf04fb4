#pragma once
// Shared set-up for the engine verification tests: everything is built directly in C++ (no registry, no plugins).
#include <memory>
#include <string>
#include <vector>

#include "granum/integrators/euler_integrator.hpp"
#include "granum/integrators/velocity_verlet_integrator.hpp"
#include "granum/kernels/rigid_rotation.hpp"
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

}  // namespace granum::test
