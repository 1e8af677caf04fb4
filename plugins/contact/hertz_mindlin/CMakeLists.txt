granum_add_plugin(contact hertz_mindlin SOURCES plugin.cpp ISA_VARIANTS avx2)
