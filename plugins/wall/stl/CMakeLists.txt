granum_add_plugin(wall stl SOURCES plugin.cpp)
