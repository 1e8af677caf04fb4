granum_add_plugin(observer aor SOURCES plugin.cpp LINK granum_plugin_helpers)
