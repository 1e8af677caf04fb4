granum_add_plugin(inserter random SOURCES plugin.cpp LINK granum_plugin_helpers)
