// Debian's Catch2WithMain is built without benchmarking; this main enables it.
#define CATCH_CONFIG_ENABLE_BENCHMARKING
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
