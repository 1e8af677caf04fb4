# Header-only helpers shared by several plugins (granum/plugin_helpers/*.hpp): the drum observers' analysis frame
# (aor, regime) and the inserters' class sequence and fit checks (random, rain). Everything in them is in an
# anonymous namespace: each plugin compiles its own copy and no two .so share a symbol.
add_library(granum_plugin_helpers INTERFACE)
target_include_directories(granum_plugin_helpers INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
