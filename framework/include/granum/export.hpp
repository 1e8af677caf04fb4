#pragma once
// Symbol visibility for the framework's public classes and functions. Plugins are built with -fvisibility=hidden;
// everything they call in libgranum is marked GRANUM_API so it stays visible.
#define GRANUM_API __attribute__((visibility("default")))
