granum_add_plugin(shape clump SOURCES plugin.cpp ellipsoid_clump.cpp)
