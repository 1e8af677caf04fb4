# granum_add_plugin(<kind> <name> SOURCES <files...> [LINK <targets...>] [ISA_VARIANTS avx2])
# granum_plugin_library(<area> <name> HEADERS <files...> [SOURCES <files...>] [LINK <targets...>])
# Builds granum_<kind>_<name>.so as a MODULE with the core's exact ABI-relevant options: hidden visibility (only
# the `granum_plugin_v1` alias is exported), -Wl,--no-undefined against libgranum (no lazy "symbol lookup error"
# mid-run), and the core's compile definitions. Works in-tree (target `granum`) and out-of-tree after
# find_package(Granum) (target `Granum::granum`).
#
# ISA_VARIANTS avx2 (for code that computes over kernels/lanes.hpp lanes, i.e. contact laws) also builds the same
# sources for AVX2 into isa-avx2/granum_<kind>_<name>.so beside it, which the loader opens instead on CPUs with
# AVX2 (granum/registry/plugin_isa.hpp). Skipped when GRANUM_ISA_VARIANTS is OFF (a -march=native build).
# granum_isa_avx2_flags(<target>): compile <target> for AVX2 so that it gives the baseline build's bits (used for
# the plugins' isa-avx2 builds and for libgranum's engine copy in lib/glibc-hwcaps/x86-64-v3). -mno-fma
# -ffp-contract=off: no fused multiply-add, so every operation rounds as in the baseline build (with -mfma the
# bit-for-bit tests, tests/integration/test_plugin_isa.cpp and engine_isa.sh, fail). EIGEN_MAX_ALIGN_BYTES=16:
# Eigen types keep the baseline's alignment (AVX would make it 32), the layout that objects crossing to and from
# libgranum have (it is part of the ABI stamp).
function(granum_isa_avx2_flags target)
  target_compile_options(${target} PRIVATE -mavx2 -mno-fma -ffp-contract=off)
  target_compile_definitions(${target} PRIVATE EIGEN_MAX_ALIGN_BYTES=16)
endfunction()

function(_granum_plugin_module target output_dir)
  if(TARGET granum)
    set(core granum)
  else()
    set(core Granum::granum)
  endif()
  target_link_libraries(${target} PRIVATE ${core} ${ARGN})
  if(TARGET granum_warnings)
    target_link_libraries(${target} PRIVATE granum_warnings)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON)
  target_link_options(${target} PRIVATE -Wl,--no-undefined)
  if(output_dir)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${output_dir}")
  endif()
endfunction()

function(granum_add_plugin kind name)
  cmake_parse_arguments(P "" "" "SOURCES;LINK;ISA_VARIANTS" ${ARGN})
  set(target granum_${kind}_${name})
  add_library(${target} MODULE ${P_SOURCES})
  set(dir "")
  if(DEFINED GRANUM_BUILD_PLUGIN_DIR)
    set(dir "${GRANUM_BUILD_PLUGIN_DIR}")
  endif()
  _granum_plugin_module(${target} "${dir}" ${P_LINK})
  if(DEFINED GRANUM_PLUGIN_INSTALL_DIR AND NOT GRANUM_PLUGIN_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION "${GRANUM_PLUGIN_INSTALL_DIR}")
  endif()
  set_property(GLOBAL APPEND PROPERTY GRANUM_PLUGIN_TARGETS ${target})

  if(NOT GRANUM_ISA_VARIANTS)
    return()
  endif()
  foreach(isa ${P_ISA_VARIANTS})
    if(NOT isa STREQUAL "avx2")
      message(FATAL_ERROR "granum_add_plugin(${kind} ${name}): unknown ISA variant '${isa}' (known: avx2)")
    endif()
    set(vtarget ${target}_isa_${isa})
    add_library(${vtarget} MODULE ${P_SOURCES})
    set(vdir "${CMAKE_CURRENT_BINARY_DIR}/isa-${isa}")
    if(dir)
      set(vdir "${dir}/isa-${isa}")
    endif()
    _granum_plugin_module(${vtarget} "${vdir}" ${P_LINK})
    set_target_properties(${vtarget} PROPERTIES OUTPUT_NAME ${target})
    granum_isa_avx2_flags(${vtarget})
    # The variant's own copies of inline and template functions serve its calls, not the baseline copies that
    # libgranum exports under the same names.
    target_link_options(${vtarget} PRIVATE -Wl,-Bsymbolic-functions)
    if(DEFINED GRANUM_PLUGIN_INSTALL_DIR AND NOT GRANUM_PLUGIN_NO_INSTALL)
      install(TARGETS ${vtarget} LIBRARY DESTINATION "${GRANUM_PLUGIN_INSTALL_DIR}/isa-${isa}")
    endif()
    set_property(GLOBAL APPEND PROPERTY GRANUM_PLUGIN_TARGETS ${vtarget})
  endforeach()
endfunction()

# granum_plugin_library(<area> <name> HEADERS <files...> [SOURCES <files...>] [LINK <targets...>]): publishes a
# plugin folder's classes or laws as granum/<area>/<file> (area: laws, walls, integrators), for other plugins'
# presets to compose with and for tests and benchmarks to build in-process. The files stay in the plugin's folder
# (its author edits them there); the build sees the headers through symbolic links under <build>/plugin_api/<name>/,
# one root per library, so that linking one exposes its own headers only. Targets:
#   granum_<area>_<name>_headers  INTERFACE: the include root (what the plugin module itself links; it compiles
#                                 the SOURCES in its own list, so its ISA variants get them too);
#   granum_<area>_<name>          INTERFACE (headers only) or, with SOURCES, a STATIC library of them for tests.
# Headers are installed with the SDK under include/granum/<area>/.
function(granum_plugin_library area name)
  cmake_parse_arguments(L "" "" "HEADERS;SOURCES;LINK" ${ARGN})
  set(root "${CMAKE_BINARY_DIR}/plugin_api/${name}")
  file(MAKE_DIRECTORY "${root}/granum/${area}")
  set(headers "")
  foreach(h ${L_HEADERS})
    get_filename_component(file "${h}" NAME)
    get_filename_component(source "${h}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    file(CREATE_LINK "${source}" "${root}/granum/${area}/${file}" SYMBOLIC)
    list(APPEND headers "${source}")
  endforeach()
  set(target granum_${area}_${name})
  add_library(${target}_headers INTERFACE)
  target_include_directories(${target}_headers INTERFACE $<BUILD_INTERFACE:${root}>)
  if(L_LINK)
    target_link_libraries(${target}_headers INTERFACE ${L_LINK})
  endif()
  if(L_SOURCES)
    add_library(${target} STATIC ${L_SOURCES})
    # The SDK's headers only: the symbols come from whatever the consumer links (libgranum or the static modules a
    # unit test links), so a test never gets two copies of the core.
    if(TARGET granum_sdk_headers)
      target_link_libraries(${target} PUBLIC granum_sdk_headers ${target}_headers)
    else()
      target_link_libraries(${target} PUBLIC Granum::granum ${target}_headers)
    endif()
    if(TARGET granum_warnings)
      target_link_libraries(${target} PRIVATE granum_warnings)
    endif()
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXCLUDE_FROM_ALL ON)
  else()
    add_library(${target} INTERFACE)
    target_link_libraries(${target} INTERFACE ${target}_headers)
  endif()
  if(DEFINED GRANUM_PLUGIN_INSTALL_DIR AND NOT GRANUM_PLUGIN_NO_INSTALL)
    install(FILES ${headers} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/granum/${area}")
  endif()
endfunction()
