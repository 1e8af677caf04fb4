granum_add_plugin(integrator velocity_verlet SOURCES plugin.cpp)
