# The rolling laws are composed by the hertz_mindlin and linear_coulomb presets: published as granum/laws/rolling.hpp.
granum_plugin_library(laws rolling HEADERS rolling.hpp)
granum_add_plugin(contact rolling SOURCES plugin.cpp LINK granum_laws_rolling ISA_VARIANTS avx2)
