# granum_add_plugin(<kind> <name> SOURCES <files...> [LINK <targets...>] [ISA_VARIANTS avx2])
# granum_plugin_laws(<name> HEADERS <files...> [LINK <law targets...>])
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

# granum_plugin_laws(<name> HEADERS <files...> [LINK <law targets...>]): publishes a plugin folder's header-only
# laws as granum/laws/<file> (INTERFACE target granum_laws_<name>), for other plugins' presets and for tests to
# compose with. The headers stay in the plugin's folder (its author edits them there); the build sees them through
# symbolic links under <build>/laws/<name>/, one root per library, so that linking a law library exposes its own
# headers only. Installed with the SDK under include/granum/laws/.
function(granum_plugin_laws name)
  cmake_parse_arguments(L "" "" "HEADERS;LINK" ${ARGN})
  set(root "${CMAKE_BINARY_DIR}/laws/${name}")
  file(MAKE_DIRECTORY "${root}/granum/laws")
  set(sources "")
  foreach(h ${L_HEADERS})
    get_filename_component(file "${h}" NAME)
    get_filename_component(source "${h}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    file(CREATE_LINK "${source}" "${root}/granum/laws/${file}" SYMBOLIC)
    list(APPEND sources "${source}")
  endforeach()
  add_library(granum_laws_${name} INTERFACE)
  target_include_directories(granum_laws_${name} INTERFACE $<BUILD_INTERFACE:${root}>)
  if(L_LINK)
    target_link_libraries(granum_laws_${name} INTERFACE ${L_LINK})
  endif()
  if(DEFINED GRANUM_PLUGIN_INSTALL_DIR AND NOT GRANUM_PLUGIN_NO_INSTALL)
    install(FILES ${sources} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/granum/laws")
  endif()
endfunction()
