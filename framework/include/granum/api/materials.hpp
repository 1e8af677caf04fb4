#pragma once
// Materials ([materials.NAME]) and per-pair interaction parameters ([interactions."a-b"]), validated by the core
// against the schemas that the chosen contact model declares.
#include <map>
#include <string>
#include <vector>

#include "granum/core/types.hpp"
#include "granum/export.hpp"
#include "granum/params.hpp"

namespace granum {

struct Material {
  std::string name;
  Real shear_modulus = 0;  // G, Pa
  Real poisson_ratio = 0;  // nu
  Real density = 0;        // rho, kg/m^3
  std::map<std::string, Real> extra;  // further keys a contact model declared (e.g. surface energy)
  Real youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson_ratio); }
};

class GRANUM_API MaterialTable {
 public:
  Index add(Material m);
  Index id(const std::string& name) const;  // -1 if unknown
  const Material& operator[](Index i) const { return items_[static_cast<std::size_t>(i)]; }
  Index size() const { return static_cast<Index>(items_.size()); }
  std::vector<std::string> names() const;

 private:
  std::vector<Material> items_;
};

// Interaction values for every ordered-or-not pair of materials (symmetric). Keys are those the contact model
// declared in ContactModelInfo::pair_params; defaults are filled in.
class GRANUM_API InteractionTable {
 public:
  explicit InteractionTable(Index n_materials = 0) : n_(n_materials), values_(static_cast<std::size_t>(n_ * n_)) {}
  void set(Index a, Index b, const std::string& key, Real v);
  Real get(Index a, Index b, const std::string& key) const;  // throws logic_error if never set
  bool has(Index a, Index b, const std::string& key) const;
  Index n_materials() const { return n_; }

 private:
  Index n_;
  std::vector<std::map<std::string, Real>> values_;
};

}  // namespace granum
