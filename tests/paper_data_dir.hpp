#pragma once
// Where the paper's published tables are (share/data/paper/, GRANUM_SHARE_DIR set by tests/CMakeLists.txt): one
// definition for every test that reproduces a printed number (a per-file copy collides in a unity build).
#include <string>

namespace granum::test {

inline const std::string kPaper = std::string(GRANUM_SHARE_DIR) + "/data/paper/";

}  // namespace granum::test
