#include "granum/api/materials.hpp"

#include <stdexcept>

namespace granum {

Index MaterialTable::add(Material m) {
  items_.push_back(std::move(m));
  return static_cast<Index>(items_.size() - 1);
}

Index MaterialTable::id(const std::string& name) const {
  for (std::size_t i = 0; i < items_.size(); ++i)
    if (items_[i].name == name) return static_cast<Index>(i);
  return -1;
}

std::vector<std::string> MaterialTable::names() const {
  std::vector<std::string> n;
  for (const auto& m : items_) n.push_back(m.name);
  return n;
}

void InteractionTable::set(Index a, Index b, const std::string& key, Real v) {
  values_[static_cast<std::size_t>(a * n_ + b)][key] = v;
  values_[static_cast<std::size_t>(b * n_ + a)][key] = v;
}

bool InteractionTable::has(Index a, Index b, const std::string& key) const {
  const auto& m = values_[static_cast<std::size_t>(a * n_ + b)];
  return m.count(key) != 0;
}

Real InteractionTable::get(Index a, Index b, const std::string& key) const {
  const auto& m = values_[static_cast<std::size_t>(a * n_ + b)];
  auto it = m.find(key);
  if (it == m.end()) throw std::logic_error("interaction parameter '" + key + "' not set for this material pair");
  return it->second;
}

}  // namespace granum
