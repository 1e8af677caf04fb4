granum_plugin_library(laws hertz_mindlin HEADERS normal_hertz.hpp tangential_mindlin.hpp)
granum_add_plugin(contact hertz_mindlin SOURCES plugin.cpp LINK granum_laws_hertz_mindlin granum_laws_rolling
                  ISA_VARIANTS avx2)
