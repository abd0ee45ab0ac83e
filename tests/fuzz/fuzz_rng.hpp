// The fuzz smoke runs' random numbers: a fixed sequence for a seed on every platform, unlike the
// standard distributions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace snake::fuzz {

struct Rng {
  std::uint64_t state;
  std::uint32_t next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(state >> 33);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : next() % n; }
  std::uint8_t byte() { return static_cast<std::uint8_t>(next()); }
};

}  // namespace snake::fuzz
