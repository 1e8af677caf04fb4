find_package(Catch2 2 REQUIRED)
include(Catch)

# The instrumented CI build (tests/fuzz/fuzz_hook.cmake sets GRANUM_FUZZ) keeps ASan + UBSan in the tests but drops
# the libFuzzer coverage hooks (only the code under fuzzing needs them) and compiles the test code at -O0: the time
# most tests run is spent in the framework and plugins, which stay at -O1. test_engine (it instantiates the contact
# kernels in its own files), test_study and test_trace stay at -O1: a test executable links the statistics modules
# statically, and the linker keeps ONE copy of each inline Eigen function, which may be the test file's -O0 copy,
# so the library's own least squares then ran unoptimised (study's joint posterior test 206 s instead of 92 s at -O0;
# the trace's negative control 47 s instead of 13 s). Measured on one test file with clang 14: 12.3 s at -O1 with
# the hooks, 5.5 s at -O0 without.
if(GRANUM_FUZZ)
  add_compile_options(-fno-sanitize=fuzzer-no-link -O0)
endif()

# One Catch2 main for every test executable (CATCH_CONFIG_MAIN only there). -O1: this one unit holds the whole
# header-only Catch2 implementation (24 s of CPU at -O3), none of which is timed by a test.
add_library(granum_catch_main OBJECT main.cpp)
target_link_libraries(granum_catch_main PUBLIC Catch2::Catch2)
if(NOT GRANUM_FUZZ)
  target_compile_options(granum_catch_main PRIVATE -O1)
endif()

set(GRANUM_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(GRANUM_SHARE_DIR "${CMAKE_SOURCE_DIR}/share")  # the paper's tables: share/data/paper/

# granum_unit_test(<module>): tests/unit/<module>/*.cpp -> test_<module>, linked against that module alone.
function(granum_unit_test module)
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/*.cpp")
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${module} ${srcs} $<TARGET_OBJECTS:granum_catch_main>)
  # extra libraries first: the plugins' static libraries (granum_plugin_library) take their core symbols from the
  # module's static libraries, which must come after them on the link line
  target_link_libraries(test_${module} PRIVATE ${ARGN} granum_${module} Catch2::Catch2 granum_warnings)
  target_include_directories(test_${module} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")  # the shared test headers (reduced_size.hpp, ...)
  target_compile_definitions(test_${module} PRIVATE
    GRANUM_TEST_DATA_DIR="${GRANUM_TEST_DATA_DIR}"
    GRANUM_SHARE_DIR="${GRANUM_SHARE_DIR}"
    GRANUM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GRANUM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # --warn NoTests: a ctest entry whose filter matches no test case fails instead of passing with nothing run (a
  # ';' in a test name made ctest split it into two such entries: three tests ran nowhere ).
  catch_discover_tests(test_${module} TEST_PREFIX "${module}: " EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS "unit;${module}")
endfunction()

foreach(m core io geometry analysis output scenario campaign)
  granum_unit_test(${m})
endforeach()
# The study and trace tests also drive `granum study ...` and `granum trace ...` in-process, through the
# executable's command library (framework/app/), to check its option handling, messages and exit codes.
granum_unit_test(study granum_app_study granum_uncertainty)  # the study commands include posterior and joint
granum_unit_test(uncertainty granum_app_study)
granum_unit_test(trace granum_app_trace)
# The executable's argv parser, alone (the app library before the io module it reads numbers with).
add_executable(test_app unit/app/test_arguments.cpp $<TARGET_OBJECTS:granum_catch_main>)
target_link_libraries(test_app PRIVATE granum_app_arguments granum_io Catch2::Catch2 granum_warnings)
catch_discover_tests(test_app TEST_PREFIX "app: " EXTRA_ARGS --warn NoTests PROPERTIES LABELS "unit;app")
# The engine's verification tests drive the shipped contact laws, walls and integrators in-process (published by
# their plugins: granum_plugin_library()).
granum_unit_test(engine granum_laws_hertz_mindlin granum_laws_rolling granum_laws_linear_coulomb granum_laws_cohesion granum_walls_drum
                 granum_walls_plane granum_walls_stl granum_integrators_euler granum_integrators_velocity_verlet)
# A unity build (CMAKE_UNITY_BUILD=ON, as CI's scripts use) merges a target's files: each test file keeps its helpers
# in a namespace of its own (test_<file>_cases), so same-named helpers of two files do not collide. The statistics
# tests are merged into few, large units: their costly part is instantiating the same Eigen decompositions and
# products, once per unit (a whole module in one unit compiled in 55 % of the CPU time of its five default units).
foreach(t test_study test_uncertainty test_trace)
  if(TARGET ${t})
    set_target_properties(${t} PROPERTIES UNITY_BUILD_BATCH_SIZE 24)
  endif()
endforeach()
if(GRANUM_FUZZ)
  foreach(t test_engine test_study test_uncertainty test_trace)
    if(TARGET ${t})
      target_compile_options(${t} PRIVATE -O1)  # after the directory's -O0: the last -O wins
    endif()
  endforeach()
endif()

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt")
  add_subdirectory(integration)
endif()
