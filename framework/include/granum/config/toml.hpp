#pragma once
// The only place TOML++ is included from. Fixes the exception mode (part of the ABI stamp).
#ifndef TOML_EXCEPTIONS
#define TOML_EXCEPTIONS 1
#endif
#include <toml++/toml.h>
