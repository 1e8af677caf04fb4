granum_add_plugin(integrator euler SOURCES plugin.cpp)
