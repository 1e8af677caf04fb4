granum_add_plugin(contact linear_coulomb SOURCES plugin.cpp)
