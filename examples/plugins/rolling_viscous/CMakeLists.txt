# An out-of-tree contact sub-model built against an INSTALLED Granum — no recompilation of Granum needed:
#   cmake -S examples/plugins/rolling_viscous -B build-viscous -DCMAKE_PREFIX_PATH=<granum install prefix>
#   cmake --build build-viscous
#   GRANUM_PLUGIN_PATH=build-viscous granum run scenario.toml
cmake_minimum_required(VERSION 3.25)
project(granum_rolling_viscous LANGUAGES CXX)
find_package(Granum 0.1 REQUIRED)
set(GRANUM_PLUGIN_NO_INSTALL ON)
granum_add_plugin(contact viscous SOURCES viscous.cpp)
