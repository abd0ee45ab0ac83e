// The allocation tests' own main: this executable replaces the global allocator
// (counting_allocator.cpp), so it does not share the other test executables' Catch main.

#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

int main(int argc, char** argv) {
  return Catch::Session().run(argc, argv);
}
