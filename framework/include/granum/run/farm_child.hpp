#pragma once
// A `granum run` started by the campaign farm dies with the farm: a campaign killed with kill -9 must not leave its
// runs going, where they would race the runs of the resumed campaign in the same folders. The farm puts its process
// id into the child's environment; the child asks the kernel for SIGKILL when that process goes (Linux
// PR_SET_PDEATHSIG) and exits at once if it has gone already.
#include "granum/export.hpp"

namespace granum::run {

inline constexpr const char* kFarmParentVariable = "GRANUM_FARM_PARENT_PID";

// Call first thing in a run: a no-op unless kFarmParentVariable is set.
GRANUM_API void follow_farm_parent();

}  // namespace granum::run
