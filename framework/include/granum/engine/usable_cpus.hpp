#pragma once
// The CPUs this process may use (affinity mask, cgroup CPU quota; OMP_NUM_THREADS when set): the default thread
// count of a run ([simulation] threads = 0).
#include "granum/export.hpp"

namespace granum {

GRANUM_API int usable_cpus();

}  // namespace granum
