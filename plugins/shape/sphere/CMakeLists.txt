granum_add_plugin(shape sphere SOURCES plugin.cpp)
