granum_add_plugin(shape multisphere_axial SOURCES plugin.cpp)
