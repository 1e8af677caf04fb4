granum_add_plugin(observer mass_check SOURCES plugin.cpp)
