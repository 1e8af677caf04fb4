granum_plugin_library(integrators velocity_verlet HEADERS velocity_verlet_integrator.hpp
                      SOURCES velocity_verlet_integrator.cpp)
granum_add_plugin(integrator velocity_verlet SOURCES plugin.cpp velocity_verlet_integrator.cpp
                  LINK granum_integrators_velocity_verlet_headers ISA_VARIANTS avx2)
