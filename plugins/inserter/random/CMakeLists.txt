granum_add_plugin(inserter random SOURCES plugin.cpp)
