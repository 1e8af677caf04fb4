# Tests that go through libgranum.so, the real plugins and the granum executable.
add_subdirectory(${CMAKE_SOURCE_DIR}/tests/plugins ${CMAKE_BINARY_DIR}/test_plugins_build)

file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(test_integration ${srcs} $<TARGET_OBJECTS:granum_catch_main>)
# In a unity build its files are merged like the unit tests' (each file's helpers in a namespace of its own).
target_link_libraries(test_integration PRIVATE granum_internal Catch2::Catch2 nlohmann_json::nlohmann_json granum_warnings
                      granum_laws_hertz_mindlin granum_laws_rolling granum_walls_drum granum_walls_plane
                      granum_integrators_euler granum_integrators_velocity_verlet)  # test_plugin_isa: in-process
target_include_directories(test_integration PRIVATE "${CMAKE_SOURCE_DIR}/tests")  # the shared test headers
get_property(plugin_targets GLOBAL PROPERTY GRANUM_PLUGIN_TARGETS)
add_dependencies(test_integration granum_cli granum_test_good granum_test_bad_abi granum_test_no_entry
                 granum_test_duplicate granum_test_empty ${plugin_targets})
target_compile_definitions(test_integration PRIVATE
  GRANUM_TEST_PLUGIN_DIR="${GRANUM_TEST_PLUGIN_DIR}"
  GRANUM_BUILD_PLUGIN_DIR="${GRANUM_BUILD_PLUGIN_DIR}"
  GRANUM_EXE="$<TARGET_FILE:granum_cli>"
  GRANUM_TEST_DATA_DIR="${GRANUM_TEST_DATA_DIR}"
  GRANUM_SHARE_DIR="${GRANUM_SHARE_DIR}"
  GRANUM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GRANUM_BINARY_DIR="${CMAKE_BINARY_DIR}"
  GRANUM_ISA_VARIANTS_BUILT=$<BOOL:${GRANUM_ISA_VARIANTS}>)
catch_discover_tests(test_integration TEST_PREFIX "integration: " EXTRA_ARGS --warn NoTests  # see tests/CMakeLists.txt
                     PROPERTIES LABELS "integration")

# A contact law built out of tree against the installed Granum, then loaded by a scenario.
add_test(NAME "integration: out-of-tree plugin built with find_package(Granum) runs a scenario"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties("integration: out-of-tree plugin built with find_package(Granum) runs a scenario"
                     PROPERTIES LABELS "integration;install" TIMEOUT 600)

# The AVX2 copies of libgranum and the contact plugins give the baseline builds' bits (spheres; clumps + rain).
add_test(NAME "integration: the AVX2 engine and plugins end scenarios in the baseline builds' state bit for bit"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine_isa.sh $<TARGET_FILE:granum_cli>
                 ${CMAKE_SOURCE_DIR}/tests/data/scenarios/small_drum.toml
                 ${CMAKE_SOURCE_DIR}/tests/data/scenarios/checkpoint_drum.toml)
set_tests_properties("integration: the AVX2 engine and plugins end scenarios in the baseline builds' state bit for bit"
                     PROPERTIES LABELS "integration;isa" TIMEOUT 600)

# A campaign killed with kill -9 resumes without losing or repeating points and matches an uninterrupted one.
add_test(NAME "integration: campaign killed with kill -9 resumes to the uninterrupted result"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_resume.sh $<TARGET_FILE:granum_cli>
                 ${CMAKE_SOURCE_DIR}/tests/data/studies/tiny_study.toml)
set_tests_properties("integration: campaign killed with kill -9 resumes to the uninterrupted result"
                     PROPERTIES LABELS "integration;campaign" TIMEOUT 600)

# A run killed with kill -9 and restarted from its checkpoint ends bit for bit as the uninterrupted run.
add_test(NAME "integration: run killed with kill -9 restarts from its checkpoint bit for bit"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_restart.sh $<TARGET_FILE:granum_cli>
                 ${CMAKE_SOURCE_DIR}/tests/data/scenarios/checkpoint_drum.toml)
set_tests_properties("integration: run killed with kill -9 restarts from its checkpoint bit for bit"
                     PROPERTIES LABELS "integration;checkpoint" TIMEOUT 600)

# A failing campaign point is recorded with its error; the fit is refused until --drop-failed.
add_test(NAME "integration: a failed campaign point is recorded and the fit refused until --drop-failed"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_failed_point.sh $<TARGET_FILE:granum_cli>
                 ${CMAKE_SOURCE_DIR}/tests/data/studies/tiny_study_failing.toml)
set_tests_properties("integration: a failed campaign point is recorded and the fit refused until --drop-failed"
                     PROPERTIES LABELS "integration;campaign" TIMEOUT 600)

# A campaign over two MPI ranks runs each point once, matches the single-process table, and resumes after kill -9.
if(GRANUM_MPI_FOUND)
  add_test(NAME "integration: campaign over 2 MPI ranks matches the single-process one and resumes after kill -9"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_mpi.sh $<TARGET_FILE:granum_cli>
                   ${CMAKE_SOURCE_DIR}/tests/data/studies/tiny_study.toml ${MPIEXEC_EXECUTABLE})
  set_tests_properties("integration: campaign over 2 MPI ranks matches the single-process one and resumes after kill -9"
                       PROPERTIES LABELS "integration;campaign;mpi" TIMEOUT 600)
endif()

# The simulation-backed trace through real runs of a tiny drum: a hidden rough plate is found, its friction
# recovered, the error brought to the noise; two inseparable candidates are not picked; clean data add nothing; a
# cohesive plate is found by a candidate that changes the contact model (cohesion/sjkr), and not found when absent.
add_test(NAME "integration: simulation-backed trace finds a hidden effect in a tiny drum (positive, confounded, negative, a physical candidate)"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simulation_trace.sh $<TARGET_FILE:granum_cli>
                 ${CMAKE_SOURCE_DIR}/tests/data/trace_sim)
set_tests_properties("integration: simulation-backed trace finds a hidden effect in a tiny drum (positive, confounded, negative, a physical candidate)"
                     PROPERTIES LABELS "integration;trace" TIMEOUT 1200
                     # the longest test (about 3 min in Release; reduced under ASan): start it first, so that the rest of the
                     # suite runs beside it instead of after it (a clean clone has no cost data for ctest to use)
                     COST 1000)

# The repository stands alone: no tracked file points at the development machine's reference folder.
add_test(NAME "integration: no tracked file points outside the repository"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/standalone.sh ${CMAKE_SOURCE_DIR})
set_tests_properties("integration: no tracked file points outside the repository" PROPERTIES LABELS "integration")

# The module graph declared in framework/CMakeLists.txt is the one the includes make.
add_test(NAME "integration: the declared module graph is the code's"
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/module_graph.py ${CMAKE_SOURCE_DIR})
set_tests_properties("integration: the declared module graph is the code's" PROPERTIES LABELS "integration")

# Every shipped example scenario validates and builds (granum check).
add_test(NAME "integration: every example scenario passes granum check"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_scenarios.sh $<TARGET_FILE:granum_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties("integration: every example scenario passes granum check" PROPERTIES LABELS "integration")

# docs/reference.md is generated from the schemas that validate scenarios: it must be what the build prints.
add_test(NAME "integration: docs/reference.md is what granum plugins --markdown prints"
         COMMAND bash -c "diff -u \"$1\" <(\"$0\" plugins --markdown) || { echo 'regenerate: granum plugins --markdown docs/reference.md'; exit 1; }"
                 $<TARGET_FILE:granum_cli> ${CMAKE_SOURCE_DIR}/docs/reference.md)
set_tests_properties("integration: docs/reference.md is what granum plugins --markdown prints" PROPERTIES LABELS "integration")
