#pragma once
// GRANUM_TEST_REDUCED=1 is set by the sanitizer pass of CI (scripts/sanitize.sh): the slow Monte Carlo and simulation
// tests then run at a reduced size that still walks the same code (memory errors and UB are what that pass looks
// for); their statistical assertions are made at full size by the normal (Release) suite.
#include <cstdlib>
#include <string>

namespace granum::test {

inline bool reduced_size() {
  const char* env = std::getenv("GRANUM_TEST_REDUCED");
  return env != nullptr && std::string(env) == "1";
}

}  // namespace granum::test
