#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer pass over a reduced test set (CI quality gates), in its own
# build folder build-asan (the project option GRANUM_SANITIZE adds -fsanitize=address,undefined to every target,
# framework, plugins and tests alike). Called by scripts/test.sh; exits non-zero on a build error, a failing test or
# any sanitizer report (UBSan is built with -fno-sanitize-recover, ASan aborts by default).
#
# By default the WHOLE suite is built and run (framework, plugins, every unit and integration test, the kill -9
# checkpoint and campaign tests), except the out-of-tree install test (label "install": it re-installs the tree
# and rebuilds a plugin, which proves packaging, not memory safety). About 9 minutes on 2 cores (docs/performance.md).
#
#   scripts/sanitize.sh                        build + run the suite
#   GRANUM_ASAN_JOBS=2 scripts/sanitize.sh     build jobs (default: nproc)
#   GRANUM_ASAN_TARGETS="test_io test_geometry" scripts/sanitize.sh   only these test targets (and their tests)
#   GRANUM_ASAN_UNITY=OFF scripts/sanitize.sh  compile file by file (default: unity build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${GRANUM_ASAN_BUILD_DIR:-build-asan}
jobs=${GRANUM_ASAN_JOBS:-$(nproc 2>/dev/null || echo 2)}
wanted=${GRANUM_ASAN_TARGETS:-}

# With clang++-14 (installed by scripts/install_deps.sh) this is ONE build for both CI gates: every target gets
# -fsanitize=address,undefined plus the libFuzzer coverage hooks (tests/fuzz/fuzz_hook.cmake), the test suite runs
# in it, and scripts/fuzz.sh then runs the fuzz targets of the same build (GRANUM_FUZZ_BUILD_DIR=build-asan,
# GRANUM_FUZZ_NO_BUILD=1): one instrumented build of the whole tree instead of two. Without clang: g++ with
# GRANUM_SANITIZE (no fuzz targets). -O1: the tests run ~7x faster than at -O0 (measured: a study test 24 s vs 177 s).
# -gline-tables-only: stack traces keep file:line; compiling is ~20 % faster than with full -g (measured on
# engine/simulation.cpp: 22.6 s vs 29.8 s).
# Unity build (CMAKE_UNITY_BUILD): each target's files compiled as a few merged files, so the heavy headers (Eigen,
# fmt, spdlog, toml++, Catch2) are parsed a few times per target instead of once per file; the instrumented build
# was the longest part of CI (docs/performance.md, "The CI script"). The Release build of scripts/test.sh is a unity
# build too; the README's build (file by file) is the one that catches a file missing an #include.
# GRANUM_ISA_VARIANTS=OFF: the AVX2 copies of the engine and the contact plugins are the same sources as the baseline
# builds checked here; the Release pass runs them (and checks their bits against the baseline's).
cxx=${GRANUM_ASAN_CXX:-clang++-14}
unity=${GRANUM_ASAN_UNITY:-ON}
if command -v "$cxx" > /dev/null; then
  cmake -S . -B "$build" $(scripts/generator.sh "$build") -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" \
        -DGRANUM_BUILD_BENCHMARKS=OFF -DGRANUM_BUILD_TESTS=ON -DCMAKE_UNITY_BUILD="$unity" \
        -DGRANUM_ISA_VARIANTS=OFF -DCMAKE_PROJECT_Granum_INCLUDE="$(pwd)/tests/fuzz/fuzz_hook.cmake" >/dev/null
else
  echo "sanitize.sh: $cxx not found: g++ -fsanitize=address,undefined, no fuzz targets"
  cmake -S . -B "$build" $(scripts/generator.sh "$build") -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
        -DGRANUM_SANITIZE=ON -DGRANUM_BUILD_BENCHMARKS=OFF -DGRANUM_BUILD_TESTS=ON -DCMAKE_UNITY_BUILD="$unity" \
        -DGRANUM_ISA_VARIANTS=OFF >/dev/null
fi

filter=""
if [ -n "$wanted" ]; then
  # Only the targets that exist in this tree (a module without unit tests has no test_<module>).
  # the targets of the build, from Make's `help` ("... name") or Ninja's list ("name: phony")
  available=$(cmake --build "$build" --target help | sed -n -e 's/^\.\.\. \([A-Za-z0-9_]*\).*/\1/p' \
                                                        -e 's/^\([A-Za-z0-9_]*\): .*/\1/p')
  targets=()
  regex=()
  for t in $wanted; do
    if grep -qx "$t" <<<"$available"; then
      targets+=("$t")
      regex+=("${t#test_}")
    else
      echo "sanitize.sh: no target $t in this tree, skipped"
    fi
  done
  [ ${#targets[@]} -gt 0 ] || { echo "sanitize.sh: nothing to build"; exit 1; }
  cmake --build "$build" -j"$jobs" --target "${targets[@]}"
  # catch_discover_tests names the tests "<module>:<test case>".
  filter="^($(IFS='|'; echo "${regex[*]}")):"
else
  cmake --build "$build" -j"$jobs"
fi

# detect_leaks stays ON. The plugin libraries are dlopen'ed once and cached for the life of the process by design
# (docs/architecture.md, "Lifetime"); LeakSanitizer counts them as reachable, not as leaks.
# Child processes (the granum CLI spawned by the integration tests) inherit these options.
# detect_stack_use_after_return stays at its default (off): its fake stacks made every call of the suite slower
# and CI has 20 minutes; the compilers warn of the common case (returning the address of a local: an error in the
# -Werror Release build), and `ASAN_OPTIONS=detect_stack_use_after_return=1 scripts/sanitize.sh` runs the full check.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# The slow simulation and Monte Carlo tests (tests/reduced_size.hpp: the small wheat drum, the kill -9 checkpoint
# test, the simulation-backed trace, the joint posterior, the trace's robustness rates, posterior coverage) run at a
# reduced size here: the sanitizers check memory and UB, the full-size assertions ran in the Release suite.
export GRANUM_TEST_REDUCED=1
# Two tests at a time on two cores, some of them with two OpenMP threads: a thread that waits for work sleeps
# instead of spinning (LLVM's runtime spins 200 ms by default), so it does not take the CPU from the other test.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
echo "sanitize.sh: ctest${filter:+ -R '$filter'} -LE install"
if [ -n "$filter" ]; then
  ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 1800 -R "$filter" -LE install
else
  ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 1800 -LE install
fi
