# Granum benchmarks. Not part of ctest: run them with benchmarks/run.sh (see docs/performance.md).
# The drum benchmarks run libgranum.so and the hertz_mindlin plugin, as `granum run` does.
get_property(plugin_targets GLOBAL PROPERTY GRANUM_PLUGIN_TARGETS)
foreach(bench drum_spheres drum_wheat)
  add_executable(${bench} ${bench}.cpp)
  target_link_libraries(${bench} PRIVATE granum_internal)
  target_compile_definitions(${bench} PRIVATE GRANUM_BUILD_PLUGIN_DIR="${GRANUM_BUILD_PLUGIN_DIR}")
  add_dependencies(${bench} ${plugin_targets})
endforeach()
# drum_wheat pours its bed with the granum program and reads the scenario files of the source tree
target_compile_definitions(drum_wheat PRIVATE GRANUM_EXE="$<TARGET_FILE:granum_cli>" GRANUM_BINARY_DIR="${CMAKE_BINARY_DIR}"
                           GRANUM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GRANUM_SOURCE_SHARE_DIR="${CMAKE_SOURCE_DIR}/share")
add_dependencies(drum_wheat granum_cli)
add_executable(core_latency core_latency.cpp)  # the machine's core-to-core cache-line latency (docs/performance.md)
find_package(Threads REQUIRED)
target_link_libraries(core_latency PRIVATE Threads::Threads)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_kernels bench_kernels.cpp)
  target_link_libraries(bench_kernels PRIVATE granum_internal benchmark::benchmark)
  target_compile_definitions(bench_kernels PRIVATE GRANUM_BUILD_PLUGIN_DIR="${GRANUM_BUILD_PLUGIN_DIR}")
  add_dependencies(bench_kernels ${plugin_targets})
else()
  message(STATUS "Google Benchmark not found: bench_kernels is not built")
endif()
