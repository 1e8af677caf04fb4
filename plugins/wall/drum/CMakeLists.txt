granum_add_plugin(wall drum SOURCES plugin.cpp)
