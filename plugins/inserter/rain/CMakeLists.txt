granum_add_plugin(inserter rain SOURCES plugin.cpp)
