granum_add_plugin(observer regime SOURCES plugin.cpp LINK granum_plugin_helpers)
