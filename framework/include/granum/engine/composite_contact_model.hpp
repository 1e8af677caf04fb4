#pragma once
// A contact model assembled from slot models at run time (`[contact] type = "composite"`, for teachers comparing
// sub-models): normal (required), cohesion, tangential, rolling (optional). compute() calls each slot once per
// batch in the order normal, cohesion, tangential, rolling; each slot sees its own history doubles at its offset
// (history = normal | cohesion | tangential | rolling). The fused presets (hertz_mindlin, linear_coulomb) do the same in
// one pass and are faster.
#include <vector>

#include "granum/api/contact_model.hpp"
#include "granum/export.hpp"
#include "granum/owned.hpp"

namespace granum {

class GRANUM_API CompositeContactModel final : public ContactModel {
 public:
  CompositeContactModel() = default;
  ~CompositeContactModel() override;
  // Adds a model to the slot it declares (info().slot). Throws ConfigError for a `full` model or a second model in a
  // slot. A slot model with a reach (cohesion across a gap) makes the composite's reach: the largest of its slots'.
  void add(Owned<ContactModel> model, const std::string& where = "contact");
  // Throws ConfigError when no normal model was added.
  void validate() const;

  ContactModelInfo info() const override;
  void prepare(const MaterialTable& materials, const InteractionTable& pairs) override;
  void compute(ContactBatch& batch, const StepContext& ctx) const override;
  Real reach(Real largest_radius) const override;

 private:
  struct Slot {
    Owned<ContactModel> model;
    ContactSlot slot;
    int history = 0;
    int offset = 0;
  };
  std::vector<Slot> slots_;  // kept in evaluation order
};

}  // namespace granum
