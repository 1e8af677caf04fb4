// The single Catch2 main shared by every test executable (ARCHITECTURE.md pitfall 10).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
