# libgranum is built from modules. Each module is a static PIC library over framework/src/<module>/*.cpp so that
# a unit test (and a developer) can build one module alone; libgranum.so links them all in whole.
set(GRANUM_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/include")
configure_file(include/granum/version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/include/granum/version.hpp" @ONLY)

# The plugin SDK (sdk_headers.cmake): an include root of links to those headers alone, remade at each configure so
# that a header taken off the list is gone from it.
include(sdk_headers.cmake)
set(GRANUM_SDK_INCLUDE_DIR "${CMAKE_BINARY_DIR}/sdk/include")
file(REMOVE_RECURSE "${GRANUM_SDK_INCLUDE_DIR}")
foreach(h ${GRANUM_SDK_HEADERS} granum/version.hpp)
  set(source "${GRANUM_INCLUDE_DIR}/${h}")
  if(h STREQUAL "granum/version.hpp")
    set(source "${CMAKE_CURRENT_BINARY_DIR}/include/${h}")
  endif()
  get_filename_component(dir "${GRANUM_SDK_INCLUDE_DIR}/${h}" DIRECTORY)
  file(MAKE_DIRECTORY "${dir}")
  file(CREATE_LINK "${source}" "${GRANUM_SDK_INCLUDE_DIR}/${h}" SYMBOLIC)
endforeach()
add_library(granum_sdk_headers INTERFACE)
target_include_directories(granum_sdk_headers INTERFACE "${GRANUM_SDK_INCLUDE_DIR}")
target_link_libraries(granum_sdk_headers INTERFACE Eigen3::Eigen fmt::fmt spdlog::spdlog tomlplusplus::tomlplusplus
                                                   Boost::boost)

function(granum_module name)
  cmake_parse_arguments(M "" "" "DEPENDS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp")
  # A module still being written may have no sources yet; an empty unit keeps the target valid.
  set(stub "${CMAKE_CURRENT_BINARY_DIR}/module_${name}.cpp")
  if(NOT EXISTS "${stub}")
    file(WRITE "${stub}" "// module ${name}\n")
  endif()
  add_library(granum_${name} STATIC ${srcs} ${stub})
  # The module's own include root: links to its header folders alone (granum/<name>/; the core's also the top-level
  # headers, api/, config/, registry/ and the generated version.hpp; the engine's kernels/). It reaches the modules
  # that link this one, and this one sees its dependencies' roots through them: a module that includes a header of
  # a module it does not depend on fails to compile. Remade at each configure.
  set(root "${CMAKE_CURRENT_BINARY_DIR}/module_include/${name}")
  file(REMOVE_RECURSE "${root}")
  file(MAKE_DIRECTORY "${root}/granum")
  set(owned ${name})
  if(name STREQUAL "core")
    list(APPEND owned api config registry)
    file(GLOB top_headers "${GRANUM_INCLUDE_DIR}/granum/*.hpp")
    foreach(h ${top_headers} "${CMAKE_CURRENT_BINARY_DIR}/include/granum/version.hpp")
      get_filename_component(f "${h}" NAME)
      file(CREATE_LINK "${h}" "${root}/granum/${f}" SYMBOLIC)
    endforeach()
  elseif(name STREQUAL "engine")
    list(APPEND owned kernels)
  endif()
  foreach(d ${owned})
    if(IS_DIRECTORY "${GRANUM_INCLUDE_DIR}/granum/${d}")
      file(CREATE_LINK "${GRANUM_INCLUDE_DIR}/granum/${d}" "${root}/granum/${d}" SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(granum_${name} PUBLIC $<BUILD_INTERFACE:${root}>
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(granum_${name} PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog ${M_DEPENDS}
                                        PRIVATE $<BUILD_INTERFACE:granum_warnings>)
  target_compile_definitions(granum_${name} PUBLIC GRANUM_BUILDING_CORE)
  set_property(GLOBAL APPEND PROPERTY GRANUM_MODULES granum_${name})
endfunction()

# Module graph (a module may use only those it depends on, and depends only on those it uses: checked by the test
# tests/integration/module_graph.py against every #include):
granum_module(core DEPENDS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Boost::filesystem ${CMAKE_DL_LIBS})
granum_module(io DEPENDS granum_core)
granum_module(geometry DEPENDS granum_core)
granum_module(analysis DEPENDS granum_core)
granum_module(output DEPENDS granum_geometry granum_io)
granum_module(study DEPENDS granum_io)
granum_module(uncertainty DEPENDS granum_study)
granum_module(trace DEPENDS granum_study granum_campaign)  # campaign: the run farm of simulation-backed traces
# In a unity build the two statistics modules are each one unit: most of their compile time is instantiating the
# same Eigen decompositions and matrix products (and Boost.Math's special functions) in every unit; the study module
# as one unit took 55 % of the CPU time of its five default units (g++ 12, -O3).
set_target_properties(granum_study granum_uncertainty granum_trace PROPERTIES UNITY_BUILD_BATCH_SIZE 0)
granum_module(engine DEPENDS granum_geometry)
granum_module(scenario DEPENDS granum_engine)
granum_module(run DEPENDS granum_scenario)
# The commit stamp of results.json: written at every build (only when it changes), outside the unity batches so
# that a new commit recompiles this one unit.
set(build_commit_cpp "${CMAKE_CURRENT_BINARY_DIR}/build_commit.cpp")
add_custom_target(granum_build_commit
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${build_commit_cpp}
          -P "${CMAKE_SOURCE_DIR}/cmake/WriteBuildCommit.cmake"
  BYPRODUCTS "${build_commit_cpp}" COMMENT "Stamping the build commit" VERBATIM)
target_sources(granum_run PRIVATE "${build_commit_cpp}")
set_source_files_properties("${build_commit_cpp}" PROPERTIES GENERATED TRUE SKIP_UNITY_BUILD_INCLUSION TRUE)
add_dependencies(granum_run granum_build_commit)
granum_module(campaign DEPENDS granum_study granum_run)
if(OpenMP_CXX_FOUND)
  target_link_libraries(granum_engine PUBLIC OpenMP::OpenMP_CXX)
endif()
# MPI is private to the campaign module (mpi_context.cpp): no public header includes mpi.h.
if(GRANUM_MPI_FOUND)
  target_link_libraries(granum_campaign PRIVATE MPI::MPI_CXX)
  target_compile_definitions(granum_campaign PRIVATE GRANUM_HAVE_MPI=1)
endif()

get_property(modules GLOBAL PROPERTY GRANUM_MODULES)
# Where an inline function (Eigen's small-vector expressions, ...) is compiled in several modules, the linker keeps
# the first copy, and every call that was not inlined goes to it. In the instrumented CI build the modules with the
# fuzzers' coverage hooks go last, so that the simulations do not call their instrumented copies (which put a
# callback on every comparison inside Eigen's loops; measured in perf on a sanitized drum run).
set(object_order ${modules})
if(GRANUM_FUZZ)
  list(REMOVE_ITEM object_order ${GRANUM_FUZZED_MODULES})
  list(APPEND object_order ${GRANUM_FUZZED_MODULES})
endif()
set(module_objects "")
foreach(m ${object_order})
  list(APPEND module_objects $<TARGET_OBJECTS:${m}>)
endforeach()
add_library(granum SHARED ${module_objects})
add_dependencies(granum ${modules})
add_library(granum::sdk ALIAS granum)
# What links libgranum sees the SDK alone (plugins); the CLI, tests and benchmarks link granum_internal.
target_include_directories(granum PUBLIC
  $<BUILD_INTERFACE:${GRANUM_SDK_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(granum PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog tomlplusplus::tomlplusplus Boost::boost
                                    ${CMAKE_DL_LIBS}
                      PRIVATE nlohmann_json::nlohmann_json Boost::filesystem $<BUILD_INTERFACE:granum_warnings>)
if(OpenMP_CXX_FOUND)
  target_link_libraries(granum PUBLIC OpenMP::OpenMP_CXX)
endif()
if(GRANUM_NATIVE)
  # An out-of-tree plugin must see the same Eigen alignment (EIGEN_MAX_ALIGN_BYTES, part of the ABI tag: 64 with
  # AVX-512, 16 without) and the same contact-block layout: without this the loader refuses it, rightly.
  target_compile_options(granum INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
if(GRANUM_MPI_FOUND)
  target_link_libraries(granum PRIVATE MPI::MPI_CXX)
endif()
set_target_properties(granum PROPERTIES OUTPUT_NAME granum VERSION ${PROJECT_VERSION} SOVERSION 0
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# A second libgranum whose engine module (the hot loop: contact gathering, reductions, integrators, drum wall) is
# compiled for AVX2 without FMA (the same bits, as the plugins' isa-avx2 builds), in lib/glibc-hwcaps/x86-64-v3/:
# the dynamic loader (glibc >= 2.33) opens that copy instead of lib/libgranum.so.0 on a CPU of that level, for the
# granum executable and everything else linked against libgranum (docs/performance.md has the figures).
# The other modules go in as their baseline objects, and FIRST: where an inline or template function is compiled in
# both, the linker keeps the first copy, so the statistics, I/O, ... run exactly the baseline code and only the
# engine's own functions are AVX2 code.
if(GRANUM_ISA_VARIANTS)
  set(variant_objects "")
  foreach(m ${modules})
    if(NOT m STREQUAL "granum_engine")
      list(APPEND variant_objects $<TARGET_OBJECTS:${m}>)
    endif()
  endforeach()
  get_target_property(srcs granum_engine SOURCES)
  add_library(granum_engine_isa_avx2 OBJECT ${srcs})
  # The module's dependencies (for their include paths, as system ones), include paths, definitions and options,
  # then the variant's.
  foreach(prop LINK_LIBRARIES INCLUDE_DIRECTORIES COMPILE_DEFINITIONS COMPILE_OPTIONS)
    get_target_property(${prop} granum_engine ${prop})
    if(NOT ${prop})
      set(${prop} "")
    endif()
  endforeach()
  target_link_libraries(granum_engine_isa_avx2 PRIVATE ${LINK_LIBRARIES})
  target_include_directories(granum_engine_isa_avx2 PRIVATE ${INCLUDE_DIRECTORIES})
  target_compile_definitions(granum_engine_isa_avx2 PRIVATE ${COMPILE_DEFINITIONS} GRANUM_ENGINE_ISA="avx2")
  target_compile_options(granum_engine_isa_avx2 PRIVATE ${COMPILE_OPTIONS})
  granum_isa_avx2_flags(granum_engine_isa_avx2)  # share/cmake/GranumPlugin.cmake
  list(APPEND variant_objects $<TARGET_OBJECTS:granum_engine_isa_avx2>)
  add_library(granum_isa_avx2 SHARED ${variant_objects})
  add_dependencies(granum_isa_avx2 ${modules})
  get_target_property(core_links granum LINK_LIBRARIES)
  target_link_libraries(granum_isa_avx2 PRIVATE ${core_links})
  set_target_properties(granum_isa_avx2 PROPERTIES OUTPUT_NAME granum VERSION ${PROJECT_VERSION} SOVERSION 0
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/glibc-hwcaps/x86-64-v3)
  add_dependencies(granum granum_isa_avx2)  # whatever links libgranum gets both copies built
  install(TARGETS granum_isa_avx2 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/glibc-hwcaps/x86-64-v3)
endif()

add_library(granum_internal INTERFACE)
target_link_libraries(granum_internal INTERFACE granum)
target_include_directories(granum_internal INTERFACE "${GRANUM_INCLUDE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/include")

# Every SDK header compiled with the SDK root alone: one that includes a header off the list breaks the build.
set(sdk_closed "${CMAKE_CURRENT_BINARY_DIR}/sdk_closed.cpp")
set(sdk_includes "// generated from sdk_headers.cmake\n")
foreach(h ${GRANUM_SDK_HEADERS})
  string(APPEND sdk_includes "#include \"${h}\"\n")
endforeach()
file(CONFIGURE OUTPUT "${sdk_closed}" CONTENT "${sdk_includes}")
add_library(granum_sdk_closed OBJECT "${sdk_closed}")
target_link_libraries(granum_sdk_closed PRIVATE granum_sdk_headers granum_warnings)
set_target_properties(granum_sdk_closed PROPERTIES UNITY_BUILD OFF)

# The executable's commands (framework/app/: one argv parser, each command turning its arguments into a library
# request) are static libraries, so that the statistics commands' unit tests link them against the static modules
# (tests/CMakeLists.txt); granum_main.cpp alone makes the executable. They link no granum library themselves: the
# executable adds libgranum, a test the modules. Several libraries, because a unity build merges a target's files
# into shared objects, and a test that links one of them then needs what all of its files need:
#   granum_app_arguments  the argv parser (tests/unit/app);
#   granum_app_errors     the exit contract of every command (error_contract.hpp);
#   granum_app_study      study fit/anova/optimize/posterior/joint: the study and uncertainty modules (test_study,
#                         test_uncertainty);
#   granum_app_trace      trace: the trace module and what it depends on (test_trace);
#   granum_app            run, check, plugins, study run: every module.
file(GLOB app_sources CONFIGURE_DEPENDS app/*.cpp)
file(GLOB app_study_sources CONFIGURE_DEPENDS app/cmd_study.cpp app/cmd_study_*.cpp)
list(REMOVE_ITEM app_study_sources "${CMAKE_CURRENT_SOURCE_DIR}/app/cmd_study_run.cpp")
list(FILTER app_sources EXCLUDE REGEX "/(granum_main|arguments|error_contract|cmd_trace)\\.cpp$")
list(REMOVE_ITEM app_sources ${app_study_sources})
add_library(granum_app_arguments STATIC app/arguments.cpp)
add_library(granum_app_errors STATIC app/error_contract.cpp)
add_library(granum_app_study STATIC ${app_study_sources})
add_library(granum_app_trace STATIC app/cmd_trace.cpp)
add_library(granum_app STATIC ${app_sources})
target_link_libraries(granum_app_study PUBLIC granum_app_arguments granum_app_errors)
target_link_libraries(granum_app_trace PUBLIC granum_app_arguments granum_app_errors)
target_link_libraries(granum_app PUBLIC granum_app_study granum_app_trace)
foreach(t granum_app_arguments granum_app_errors granum_app_study granum_app_trace granum_app)
  target_include_directories(${t} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/app"
                             PRIVATE "${GRANUM_INCLUDE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/include")
  target_link_libraries(${t} PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog tomlplusplus::tomlplusplus Boost::boost
                                    nlohmann_json::nlohmann_json
                        PRIVATE granum_warnings)
endforeach()
target_compile_definitions(granum_app PRIVATE
  GRANUM_BUILD_PLUGIN_DIR="${GRANUM_BUILD_PLUGIN_DIR}"
  GRANUM_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${GRANUM_PLUGIN_INSTALL_DIR}"
  GRANUM_SOURCE_SHARE_DIR="${CMAKE_SOURCE_DIR}/share"
  GRANUM_INSTALL_SHARE_DIR="${CMAKE_INSTALL_PREFIX}/${GRANUM_SHARE_INSTALL_DIR}")

add_executable(granum_cli app/granum_main.cpp)
set_target_properties(granum_cli PROPERTIES OUTPUT_NAME granum RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(granum_cli PRIVATE granum_app granum_internal nlohmann_json::nlohmann_json granum_warnings)
