granum_add_plugin(observer vtk SOURCES plugin.cpp)
