granum_plugin_library(walls plane HEADERS plane_wall.hpp SOURCES plane_wall.cpp)
granum_add_plugin(wall plane SOURCES plugin.cpp plane_wall.cpp LINK granum_walls_plane_headers)
