#pragma once
// Contact models. The core detects contacts, fills a batch of ContactIn records and calls the model ONCE PER BATCH
// (about 1–4k contacts); the model never pays a virtual call per contact. Write a law with
// granum/kernels/batched_contact_model.hpp and the loop inlines and vectorises inside the plugin.
//
// Sign conventions (PHYSICS.md §0): n is the unit normal from j to i (for a wall contact, from the wall to the
// particle); overlap > 0; v_rel is the velocity of i's material point at the contact minus j's (negative v_rel·n on
// approach); lever arms c_i = r_i − overlap/2 from each sphere centre to the contact point. The model writes the force
// on i (j receives −force) and the torques about each SPHERE centre; the core moves them onto the clump bodies.
#include <span>
#include <string>
#include <vector>

#include "granum/api/materials.hpp"
#include "granum/core/types.hpp"
#include "granum/export.hpp"
#include "granum/params.hpp"

namespace granum {

enum class ContactSlot { normal, tangential, rolling, cohesion, full };
GRANUM_API const char* to_string(ContactSlot s);

struct ContactIn {
  Vec3 n;          // unit normal, j -> i
  Real overlap;    // > 0, m
  Vec3 v_rel;      // relative velocity of the contact points (i minus j), m/s
  Vec3 omega_i;    // angular velocity of i's body, rad/s
  Vec3 omega_j;    // of j's body (zero for walls)
  Real r_i, r_j;   // sphere radii (r_j = 0 for walls)
  Real r_eff;      // R* (walls: r_i)
  Real m_eff;      // m* from the BODY masses (walls: m_i)
  Real arm_i;      // distance contact point -> centre of mass of i's body (EDEM's rolling lever)
  Real arm_j;      // same for j (0 for walls)
  Index pair;      // material pair index = mat_i * n_materials + mat_j
  bool wall;       // j is a wall
};

struct ContactOut {
  Vec3 force;      // on i, N
  Vec3 torque_i;   // about i's sphere centre, N m
  Vec3 torque_j;   // about j's sphere centre, N m (ignored for walls)
  Real fn;         // signed normal force magnitude incl. damping (> 0 repulsive), N; written by the normal slot
  Real fn_elastic; // elastic part of the normal force, N
  Real energy;     // elastic energy stored in the contact's springs (normal, tangential, rolling), J; each law adds
                   // its own (0 is allowed for a law without a potential), summed into SimView::elastic_energy
};

struct StepContext {
  Real dt = 0;
  Real time = 0;
  long long step = 0;
};

// Spans over contacts [0, size). history has history_stride doubles per contact; a slot sees its own doubles at
// history + k*history_stride + history_offset (the composite sets the offset).
struct ContactBatch {
  std::span<const ContactIn> in;
  std::span<ContactOut> out;
  Real* history = nullptr;
  int history_stride = 0;
  int history_offset = 0;
  std::size_t size() const { return in.size(); }
};

struct ContactModelInfo {
  ContactSlot slot = ContactSlot::full;
  ParamSchema material_params;  // keys each [materials.*] table must provide (beyond the core's G, nu, rho)
  ParamSchema pair_params;      // keys of [interactions."a-b"]
  int history_doubles = 0;      // per-contact state this model keeps
  bool cohesive = false;        // may act beyond touching (needs a contact margin)
};

class GRANUM_API ContactModel {
 public:
  virtual ~ContactModel();
  virtual ContactModelInfo info() const = 0;
  // Mixes material and pair parameters once per (material i, material j), before the run.
  virtual void prepare(const MaterialTable& materials, const InteractionTable& pairs) = 0;
  // Adds this model's contribution to out[] for the whole batch. Slots run in the order normal, cohesion,
  // tangential, rolling: later slots read out[k].fn. `full` models do everything.
  virtual void compute(ContactBatch& batch, const StepContext& ctx) const = 0;
};

}  // namespace granum
