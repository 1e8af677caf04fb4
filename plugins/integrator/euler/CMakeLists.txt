granum_plugin_library(integrators euler HEADERS euler_integrator.hpp SOURCES euler_integrator.cpp)
granum_add_plugin(integrator euler SOURCES plugin.cpp euler_integrator.cpp LINK granum_integrators_euler_headers
                  ISA_VARIANTS avx2)
