# Every plugin lives in plugins/<kind>/<name>/ with its own CMakeLists.txt calling granum_add_plugin().
file(GLOB plugin_lists CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt")
foreach(list ${plugin_lists})
  get_filename_component(dir "${list}" DIRECTORY)
  add_subdirectory("${dir}")
endforeach()
