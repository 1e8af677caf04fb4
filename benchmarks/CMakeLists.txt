# Granum benchmarks (issue 7). Not part of ctest: run them with benchmarks/run.sh (see docs/performance.md).
add_executable(drum_spheres drum_spheres.cpp)
target_link_libraries(drum_spheres PRIVATE granum_engine)
add_executable(drum_wheat drum_wheat.cpp)
target_link_libraries(drum_wheat PRIVATE granum_engine)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_kernels bench_kernels.cpp)
  target_link_libraries(bench_kernels PRIVATE granum_engine benchmark::benchmark)
else()
  message(STATUS "Google Benchmark not found: bench_kernels is not built")
endif()
