granum_add_plugin(wall plane SOURCES plugin.cpp)
