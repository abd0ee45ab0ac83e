// The translation unit that builds the precompiled catch.hpp every test executable reuses
// (tests/CMakeLists.txt): the header is parsed once per build instead of once per test file.
