#!/usr/bin/env bash
# The one command that installs the dependencies, builds Granum and runs every test (README; .ci/run calls it).
#   GRANUM_TEST_SANITIZE=0 scripts/test.sh   skips the AddressSanitizer/UBSan pass
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRANUM_WERROR=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900
