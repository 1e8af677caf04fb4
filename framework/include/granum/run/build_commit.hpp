#pragma once
// The commit this binary was built from (git describe --always --dirty; "unknown" outside a git checkout). It is
// stamped at build time, not when the build was configured, so results.json names the code that made it.

namespace granum {
const char* build_commit() noexcept;
}  // namespace granum
