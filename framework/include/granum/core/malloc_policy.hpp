#pragma once
// The process's malloc policy for long simulations (called by the programs, never by the library: it is process
// wide).

namespace granum {

// Fixes glibc's mmap threshold at its default 128 KiB. glibc otherwise raises the threshold each time a large
// block is freed, so that after the first neighbour rebuilds the new contact lists (megabytes, re-created at every
// rebuild) come from the heap instead of fresh mappings, where the freed lists of earlier rebuilds fragment it: the
// peak RSS then grew with the number of rebuilds (60 000 spheres, 31 rebuilds: 1186 B/sphere, fixed: 989;
// docs/performance.md). Does nothing when the user set the threshold (MALLOC_MMAP_THRESHOLD_ or
// GLIBC_TUNABLES) or outside glibc.
void pin_malloc_mmap_threshold();

}  // namespace granum
