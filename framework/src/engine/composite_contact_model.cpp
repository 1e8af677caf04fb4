#include "granum/engine/composite_contact_model.hpp"

#include <algorithm>

#include "granum/diagnostics.hpp"
#include "granum/kernels/mixing.hpp"

namespace granum {

namespace {
int slot_rank(ContactSlot s) {
  switch (s) {
    case ContactSlot::normal: return 0;
    case ContactSlot::cohesion: return 1;
    case ContactSlot::tangential: return 2;
    case ContactSlot::rolling: return 3;
    case ContactSlot::full: return 4;
  }
  return 5;
}
}  // namespace

CompositeContactModel::~CompositeContactModel() = default;

void CompositeContactModel::add(Owned<ContactModel> model, const std::string& where) {
  if (!model) throw ConfigError(SourceLocation{}, where, "empty contact sub-model");
  const ContactModelInfo info = model->info();
  if (info.slot == ContactSlot::full)
    throw ConfigError(SourceLocation{}, where,
                      "a complete contact model (preset) cannot be one slot of a composite; use it alone");
  for (const auto& s : slots_)
    if (s.slot == info.slot)
      throw ConfigError(SourceLocation{}, where,
                        std::string("two models in the ") + to_string(info.slot) + " slot of the composite");
  Slot s{std::move(model), info.slot, info.history_doubles, 0};
  slots_.push_back(std::move(s));
  std::stable_sort(slots_.begin(), slots_.end(),
                   [](const Slot& a, const Slot& b) { return slot_rank(a.slot) < slot_rank(b.slot); });
  int off = 0;
  for (auto& x : slots_) {
    x.offset = off;
    off += x.history;
  }
}

void CompositeContactModel::validate() const {
  if (slots_.empty() || slots_.front().slot != ContactSlot::normal)
    throw ConfigError(SourceLocation{}, "contact", "a composite contact model needs a normal model (slot normal)");
}

ContactModelInfo CompositeContactModel::info() const {
  ContactModelInfo i;
  i.slot = ContactSlot::full;
  for (const auto& s : slots_) {
    const ContactModelInfo si = s.model->info();
    kernels::merge_schema(i.material_params, si.material_params);
    kernels::merge_schema(i.pair_params, si.pair_params);
    i.history_doubles += si.history_doubles;
  }
  return i;
}

Real CompositeContactModel::reach(Real largest_radius) const {
  Real r = 0;
  for (const auto& s : slots_) r = std::max(r, s.model->reach(largest_radius));
  return r;
}

void CompositeContactModel::prepare(const MaterialTable& materials, const InteractionTable& pairs) {
  validate();
  for (auto& s : slots_) s.model->prepare(materials, pairs);
}

void CompositeContactModel::compute(ContactBatch& batch, const StepContext& ctx) const {
  const int base = batch.history_offset;
  for (const auto& s : slots_) {
    batch.history_offset = base + s.offset;
    s.model->compute(batch, ctx);
  }
  batch.history_offset = base;
}

}  // namespace granum
