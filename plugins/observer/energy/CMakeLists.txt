granum_add_plugin(observer energy SOURCES plugin.cpp)
