granum_add_plugin(inserter list SOURCES plugin.cpp body_list.cpp LINK granum_plugin_helpers)
