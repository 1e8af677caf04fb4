// A shared library that is not a Granum plugin: it exports no `granum_plugin_v1`.
extern "C" __attribute__((visibility("default"))) int some_other_function() { return 42; }
