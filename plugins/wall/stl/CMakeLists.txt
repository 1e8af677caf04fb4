granum_plugin_library(walls stl HEADERS stl_wall.hpp SOURCES stl_wall.cpp)
granum_add_plugin(wall stl SOURCES plugin.cpp stl_wall.cpp LINK granum_walls_stl_headers)
