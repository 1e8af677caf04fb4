#include "granum/run/farm_child.hpp"

#include <csignal>
#include <cstdlib>
#include <string>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

namespace granum::run {

void follow_farm_parent() {
  const char* v = std::getenv(kFarmParentVariable);
  if (v == nullptr || *v == '\0') return;
  const long parent = std::strtol(v, nullptr, 10);
#ifdef __linux__
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
  // The farm may have died between the spawn and the prctl above: then no signal will ever come.
  if (parent > 0 && ::getppid() != static_cast<pid_t>(parent)) std::_Exit(137);
}

}  // namespace granum::run
