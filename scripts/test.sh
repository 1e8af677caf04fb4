#!/usr/bin/env bash
# The one command that installs the dependencies, builds Granum and runs every test (README; .ci/run calls it):
#   1. Release build with -Wall -Wextra -Wpedantic -Werror (a unity build; GRANUM_TEST_UNITY=OFF: file by file), the
#      whole test suite;
#   2. the whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh, build-asan);
#   3. the libFuzzer targets for the scenario loader and the STL/CSV readers, 10 s each from their seed corpus
#      (scripts/fuzz.sh; longer campaigns: GRANUM_FUZZ_SECONDS=300 scripts/fuzz.sh).
#   GRANUM_TEST_SANITIZE=0 scripts/test.sh   skips step 2;  GRANUM_TEST_FUZZ=0 skips step 3
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
scripts/install_deps.sh
start=$(date +%s)
# Unity build (each target's files merged into a few, so the heavy headers are parsed a few times per target): CI's
# time limit is 20 minutes on 2 cores. It also catches two files of one target that define the same internal name.
# A file missing an #include that a merged neighbour provides is caught by the file-by-file build of the README.
# Ninja schedules every compile as soon as its own inputs exist (Make waits for each library target a target links
# before compiling that target's files), which keeps both cores busy; a build folder made with another generator
# keeps it.
cmake -S . -B build $(scripts/generator.sh build) -DCMAKE_BUILD_TYPE=Release -DGRANUM_WERROR=ON \
      -DCMAKE_UNITY_BUILD="${GRANUM_TEST_UNITY:-ON}"
cmake --build build -j"$jobs"
# Two tests at a time, some with two OpenMP threads: waiting threads sleep rather than spin (the results do not
# depend on it; the benchmarks leave the policy at its default).
OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900
echo "test.sh: release build + suite: $(( $(date +%s) - start )) s"
if [ "${GRANUM_TEST_SANITIZE:-1}" != 0 ]; then
  t=$(date +%s)
  scripts/sanitize.sh
  echo "test.sh: sanitizer pass: $(( $(date +%s) - t )) s"
fi
if [ "${GRANUM_TEST_FUZZ:-1}" != 0 ]; then
  if command -v clang++-14 > /dev/null; then
    t=$(date +%s)
    # the fuzz targets were built with the sanitizer pass (one instrumented build); without it, fuzz.sh builds them
    if [ "${GRANUM_TEST_SANITIZE:-1}" != 0 ]; then export GRANUM_FUZZ_BUILD_DIR=build-asan GRANUM_FUZZ_NO_BUILD=1; fi
    GRANUM_FUZZ_SECONDS=${GRANUM_FUZZ_SECONDS:-10} scripts/fuzz.sh
    echo "test.sh: fuzzing: $(( $(date +%s) - t )) s"
  else
    echo "test.sh: clang++-14 not installed: fuzzing skipped"
  fi
fi
echo "test.sh: all passed in $(( $(date +%s) - start )) s"
