granum_add_plugin(inserter rain SOURCES plugin.cpp LINK granum_plugin_helpers)
