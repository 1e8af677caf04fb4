# Every plugin lives in plugins/<kind>/<name>/ with its own CMakeLists.txt calling granum_add_plugin(). Helpers that
# several plugins share live in plugins/shared/ (target granum_plugin_helpers); a plugin's laws that others compose
# with are published by that plugin (granum_plugin_laws()).
add_subdirectory(shared)
file(GLOB plugin_lists CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt")
foreach(list ${plugin_lists})
  get_filename_component(dir "${list}" DIRECTORY)
  add_subdirectory("${dir}")
endforeach()
