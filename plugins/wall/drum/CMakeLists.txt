granum_plugin_library(walls drum HEADERS drum_wall.hpp SOURCES drum_wall.cpp)
granum_add_plugin(wall drum SOURCES plugin.cpp drum_wall.cpp LINK granum_walls_drum_headers ISA_VARIANTS avx2)
