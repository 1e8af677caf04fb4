#pragma once
// FNV-1a (64 bit) of a byte string: a short, stable fingerprint of a text (a resolved scenario, a campaign's inputs).
#include <cstdint>
#include <string_view>

namespace granum {

inline std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace granum
