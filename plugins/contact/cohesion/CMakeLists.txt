# The cohesion laws, published as granum/laws/{sjkr,jkr,liquid_bridge}.hpp for presets and tests that compose them.
granum_plugin_library(laws cohesion HEADERS sjkr.hpp jkr.hpp liquid_bridge.hpp)
granum_add_plugin(contact cohesion SOURCES plugin.cpp LINK granum_laws_cohesion)
