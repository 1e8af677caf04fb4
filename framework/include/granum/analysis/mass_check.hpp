#pragma once
// Mass and bulk density of particles inside a cylindrical vessel (the paper's validation: inner radius 47.5 mm,
// height 45 mm), counting for each body the part of its volume actually inside.
//
// Volume inside: bodies entirely inside (every sphere within radius and height) count fully and bodies entirely
// outside not at all — exact. A body cut by the wall, base or rim plane is integrated numerically: columns parallel
// to the vessel axis on a square grid across the body (edge = r_min / resolution), each column exactly along the
// axis (union of the member spheres' chords, clipped to [0, height]) and counted iff its (u, v) lies inside the
// radius (a cell straddling the wall counts the share of the cell inside, from a linear ramp across it). The body's
// inside fraction is V_inside / V_total from the same grid (the grid's own error cancels to first
// order); its mass and volume inside = fraction × its mass and union volume. Error: a sphere centred on the wall of
// the paper's vessel comes out within 1e-5 of the analytic 1/2 − 3r/(32R) at resolution 12–96; bodies fully
// inside/outside are exact.
#include <optional>
#include <span>

#include "granum/core/types.hpp"

namespace granum {

struct CylindricalVessel {
  Vec3 base_centre = Vec3::Zero();  // centre of the inner bottom
  Vec3 axis = Vec3::UnitZ();        // unit, bottom → top
  Real inner_radius = 0;            // m
  Real height = 0;                  // m (fill height counted: the rim plane)
};

struct MassCheckOptions {
  int resolution = 24;                  // grid cells per smallest radius for cut bodies
  std::optional<Real> measured_mass;    // kg: when given, relative_error is filled
};

struct MassCheckResult {
  Real mass = 0;             // kg inside
  Real solid_volume = 0;     // m³ of particle volume inside
  Real vessel_volume = 0;    // π R² H
  Real bulk_density = 0;     // mass / vessel volume, kg/m³
  Real solid_fraction = 0;   // solid_volume / vessel volume
  std::size_t bodies_inside = 0, bodies_cut = 0;
  std::optional<Real> relative_error;  // (mass − measured)/measured
};

// Single spheres of one density (volume of a sphere: 4/3 π r³).
MassCheckResult mass_in_vessel(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                               const CylindricalVessel& vessel, const MassCheckOptions& options = {});

// Clumps: sphere i belongs to body body_of_sphere[i] (0 … n_bodies − 1, spheres of a body need not be contiguous);
// body_mass and body_volume (the union volume, MassProperties) per body.
MassCheckResult mass_in_vessel_clumps(std::span<const Vec3> centres, std::span<const Real> radii,
                                      std::span<const Index> body_of_sphere, std::span<const Real> body_mass,
                                      std::span<const Real> body_volume, const CylindricalVessel& vessel,
                                      const MassCheckOptions& options = {});

// Fraction (0–1) of the union of the given spheres inside the vessel (the integration described above).
Real union_fraction_inside(std::span<const Vec3> centres, std::span<const Real> radii, const CylindricalVessel& vessel,
                           int resolution = 24);

}  // namespace granum
