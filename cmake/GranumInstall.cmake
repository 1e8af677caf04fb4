# Installation: the granum executable, libgranum, the plugins (into lib/granum/plugins), the headers, share/ data
# and a CMake package, so that an out-of-tree plugin does
#   find_package(Granum REQUIRED)
#   granum_add_plugin(contact my_law SOURCES my_law.cpp)
include(CMakePackageConfigHelpers)

install(TARGETS granum EXPORT GranumTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS granum_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(granum_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(framework/sdk_headers.cmake)  # GRANUM_SDK_HEADERS
# The SDK headers only (framework/sdk_headers.cmake); the plugins' published laws, walls and integrators are
# installed by granum_plugin_library().
foreach(h ${GRANUM_SDK_HEADERS})
  get_filename_component(dir "${h}" DIRECTORY)
  install(FILES "framework/include/${h}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/${dir}")
endforeach()
install(FILES "${CMAKE_BINARY_DIR}/framework/include/granum/version.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granum)
install(FILES share/cmake/GranumPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Granum)

install(EXPORT GranumTargets NAMESPACE Granum:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Granum)
configure_package_config_file(cmake/GranumConfig.cmake.in "${CMAKE_BINARY_DIR}/GranumConfig.cmake"
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Granum
                              PATH_VARS GRANUM_PLUGIN_INSTALL_DIR)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/GranumConfigVersion.cmake" VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/GranumConfig.cmake" "${CMAKE_BINARY_DIR}/GranumConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Granum)
