granum_add_plugin(observer aor SOURCES plugin.cpp)
