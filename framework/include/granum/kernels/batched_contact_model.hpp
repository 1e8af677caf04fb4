#pragma once
// BatchedContactModel<Law>: a ContactModel whose per-batch loop lives in this header, so the law's inline eval()
// is compiled (and inlined, vectorised where possible) in the translation unit that instantiates it — the plugin's —
// behind the non-template ContactModel::compute ABI. One virtual call per batch, none per contact.
//
// A Law is a struct with
//   static constexpr ContactSlot kSlot; static constexpr int kHistory; static constexpr const char* kName;
//   struct Pair {...};                                   // mixed once per (material i, material j)
//   static ParamSchema options();                        // the law's own table options (for the registry)
//   static ParamSchema pair_params();                    // keys of [interactions."a-b"]
//   Pair mix(const MaterialTable&, const InteractionTable&, Index a, Index b) const;
//   void eval(const ContactIn&, ContactOut&, Real* history, const Pair&, const StepContext&) const;
// eval ADDS to out.force/torque_i/torque_j; a normal law also sets out.fn and out.fn_elastic.
//
// Compose<Normal, Tangential, Rolling> fuses three laws into one (compile-time composition, one pass, history
// concatenated normal|tangential|rolling). Presets such as hertz_mindlin are BatchedContactModel<Compose<...>>.
#include <algorithm>
#include <vector>

#include "granum/api/contact_model.hpp"
#include "granum/kernels/mixing.hpp"

namespace granum::kernels {

template <class N, class T, class R>
struct Compose {
  static constexpr ContactSlot kSlot = ContactSlot::full;
  static constexpr int kHistory = N::kHistory + T::kHistory + R::kHistory;
  static constexpr const char* kName = "composed";

  N normal{};
  T tangential{};
  R rolling{};

  struct Pair {
    typename N::Pair n;
    typename T::Pair t;
    typename R::Pair r;
  };

  static ParamSchema options() {
    ParamSchema s = N::options();
    merge_schema(s, T::options());
    merge_schema(s, R::options());
    return s;
  }
  static ParamSchema pair_params() {
    ParamSchema s = N::pair_params();
    merge_schema(s, T::pair_params());
    merge_schema(s, R::pair_params());
    return s;
  }
  Pair mix(const MaterialTable& m, const InteractionTable& t, Index a, Index b) const {
    return Pair{normal.mix(m, t, a, b), tangential.mix(m, t, a, b), rolling.mix(m, t, a, b)};
  }
  GRANUM_KERNEL_INLINE void eval(const ContactIn& c, ContactOut& o, Real* h, const Pair& p, const StepContext& ctx) const {
    normal.eval(c, o, h, p.n, ctx);
    tangential.eval(c, o, h + N::kHistory, p.t, ctx);
    rolling.eval(c, o, h + N::kHistory + T::kHistory, p.r, ctx);
  }
};

template <class Law>
class BatchedContactModel final : public ContactModel {
 public:
  explicit BatchedContactModel(Law law = Law{}) : law_(std::move(law)) {}

  ContactModelInfo info() const override {
    ContactModelInfo i;
    i.slot = Law::kSlot;
    i.pair_params = Law::pair_params();
    i.history_doubles = Law::kHistory;
    i.cohesive = false;
    return i;
  }

  void prepare(const MaterialTable& materials, const InteractionTable& pairs) override {
    n_ = materials.size();
    table_.assign(static_cast<std::size_t>(n_ * n_), typename Law::Pair{});
    for (Index a = 0; a < n_; ++a)
      for (Index b = 0; b < n_; ++b) table_[static_cast<std::size_t>(a * n_ + b)] = law_.mix(materials, pairs, a, b);
  }

  // flatten: everything the law calls is inlined into this loop. Without it GCC left Eigen's 3-vector `a -= k * v`
  // out of line in the composed laws (six call sites in hertz_mindlin + rolling/cdt), and each call spilled
  // the loop's vector registers (none survive a call in the x86-64 ABI).
  [[gnu::flatten]] void compute(ContactBatch& batch, const StepContext& ctx) const override {
    const std::size_t n = batch.size();
    const ContactIn* in = batch.in.data();
    ContactOut* out = batch.out.data();
    const typename Law::Pair* table = table_.data();
    const std::size_t stride = static_cast<std::size_t>(batch.history_stride);
    Real* h = batch.history ? batch.history + batch.history_offset : nullptr;
    for (std::size_t k = 0; k < n; ++k) {
      // Local copies: the laws' stores into o cannot alias c, so c's fields stay in registers across the composed
      // laws (through the arrays, every store to out[k] forced the next law to reload in[k] and recompute what
      // depends on it, e.g. sqrt(R* delta) in both the normal and the tangential law).
      const ContactIn c = in[k];
      ContactOut o = out[k];
      law_.eval(c, o, h ? h + k * stride : nullptr, table[c.pair], ctx);
      out[k] = o;
    }
  }

  const Law& law() const { return law_; }
  const typename Law::Pair& pair(Index a, Index b) const { return table_[static_cast<std::size_t>(a * n_ + b)]; }

 private:
  Law law_;
  Index n_ = 0;
  std::vector<typename Law::Pair> table_;
};

}  // namespace granum::kernels
