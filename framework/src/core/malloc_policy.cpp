#include "granum/core/malloc_policy.hpp"

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace granum {

void pin_malloc_mmap_threshold() {
#if defined(__GLIBC__)
  if (std::getenv("MALLOC_MMAP_THRESHOLD_")) return;
  if (const char* t = std::getenv("GLIBC_TUNABLES"); t && std::strstr(t, "malloc.mmap_threshold")) return;
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);  // setting it at all turns off the dynamic adjustment
#endif
}

}  // namespace granum
