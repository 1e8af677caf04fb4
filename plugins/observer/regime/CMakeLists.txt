granum_add_plugin(observer regime SOURCES plugin.cpp)
