# granum_add_plugin(<kind> <name> SOURCES <files...> [LINK <targets...>])
# Builds granum_<kind>_<name>.so as a MODULE with the core's exact ABI-relevant options: hidden visibility (only
# the `granum_plugin_v1` alias is exported), -Wl,--no-undefined against libgranum (no lazy "symbol lookup error"
# mid-run), and the core's compile definitions. Works in-tree (target `granum`) and out-of-tree after
# find_package(Granum) (target `Granum::granum`).
function(granum_add_plugin kind name)
  cmake_parse_arguments(P "" "" "SOURCES;LINK" ${ARGN})
  set(target granum_${kind}_${name})
  add_library(${target} MODULE ${P_SOURCES})
  if(TARGET granum)
    set(core granum)
  else()
    set(core Granum::granum)
  endif()
  target_link_libraries(${target} PRIVATE ${core} ${P_LINK})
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
  if(DEFINED GRANUM_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${GRANUM_BUILD_PLUGIN_DIR}")
  endif()
  if(DEFINED GRANUM_PLUGIN_INSTALL_DIR AND NOT GRANUM_PLUGIN_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION "${GRANUM_PLUGIN_INSTALL_DIR}")
  endif()
  set_property(GLOBAL APPEND PROPERTY GRANUM_PLUGIN_TARGETS ${target})
endfunction()
