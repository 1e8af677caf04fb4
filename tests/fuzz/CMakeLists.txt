# libFuzzer targets. Built by scripts/fuzz.sh, which configures the whole project with clang++-14 in
# build-fuzz and includes tests/fuzz/fuzz_hook.cmake right after project(): that file adds
# -fsanitize=address,undefined to every target (framework, plugins, tests) and includes this file at the end of the
# top-level CMakeLists.txt (as an include, so paths are taken from CMAKE_CURRENT_LIST_DIR; add_subdirectory() would
# work the same). Used any other way (e.g. with g++),
# this folder adds nothing.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT GRANUM_FUZZ)
  return()
endif()

set(fuzz_link -fsanitize=fuzzer,address,undefined)

# Coverage feedback (-fsanitize=fuzzer-no-link: 8-bit edge counters and a callback on every comparison) in the
# modules whose input the fuzzers write: the TOML scenario loader, the CSV and STL readers, the schemas and the
# parameter tables. Not in the engine, the plugins, the statistics or the tests: the test suite runs in this same
# build (scripts/sanitize.sh), and the hooks would put a call on every comparison of its simulations.
foreach(m ${GRANUM_FUZZED_MODULES})
  target_compile_options(${m} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
set(fuzz_dir "${CMAKE_CURRENT_LIST_DIR}")

# STL and CSV readers: linked against their module alone (small, fast to build).
add_executable(fuzz_stl ${fuzz_dir}/fuzz_stl.cpp)
set_target_properties(fuzz_stl PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
target_link_libraries(fuzz_stl PRIVATE granum_geometry)
target_link_options(fuzz_stl PRIVATE ${fuzz_link})

add_executable(fuzz_csv ${fuzz_dir}/fuzz_csv.cpp)
set_target_properties(fuzz_csv PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
target_link_libraries(fuzz_csv PRIVATE granum_io)
target_link_options(fuzz_csv PRIVATE ${fuzz_link})

# Scenario loader: libgranum.so and the real plugins, loaded from this build's plugin folder.
add_executable(fuzz_scenario ${fuzz_dir}/fuzz_scenario.cpp)
set_target_properties(fuzz_scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
target_link_libraries(fuzz_scenario PRIVATE granum_internal)
target_link_options(fuzz_scenario PRIVATE ${fuzz_link})
target_compile_definitions(fuzz_scenario PRIVATE GRANUM_FUZZ_PLUGIN_DIR="${GRANUM_BUILD_PLUGIN_DIR}"
                                                 GRANUM_FUZZ_SHARE_DIR="${CMAKE_SOURCE_DIR}/share")
get_property(fuzz_plugin_targets GLOBAL PROPERTY GRANUM_PLUGIN_TARGETS)
if(fuzz_plugin_targets)
  add_dependencies(fuzz_scenario ${fuzz_plugin_targets})
  # Clang links the sanitizer and fuzzer runtimes into executables only: a plugin MODULE gets the __asan_* and
  # __sanitizer_cov_* symbols from the executable that dlopens it. GranumPlugin.cmake links plugins with
  # -Wl,--no-undefined, which would refuse those symbols; `-z undefs` (later on the line) lifts it for this build.
  foreach(t ${fuzz_plugin_targets})
    target_link_options(${t} PRIVATE -Wl,-z,undefs)
  endforeach()
endif()
