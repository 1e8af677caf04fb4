# The cohesion laws, published as granum/laws/sjkr.hpp for presets and tests that compose them.
granum_plugin_library(laws cohesion HEADERS sjkr.hpp)
granum_add_plugin(contact cohesion SOURCES plugin.cpp LINK granum_laws_cohesion)
