// A deterministic stand-in for libFuzzer, built with any compiler, so the normal test suite runs
// the fuzz target too: 20000 inputs mutated from the protocol test vectors with a fixed seed.
//
//   fuzz_status_parser_smoke                      run the corpus (ctest: "fuzz: status parser
//   smoke") fuzz_status_parser_smoke FILE...              replay inputs, e.g. a crash file from
//   libFuzzer fuzz_status_parser_smoke --write-seeds DIR    write the seed inputs as a libFuzzer
//   corpus

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_rng.hpp"

#include "snake/bus/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using snake::fuzz::Rng;

using Bytes = std::vector<std::uint8_t>;
using namespace snake::dxl2;

Bytes hex(std::string_view text) {
  Bytes bytes;
  for (std::size_t i = 0; i + 1 < text.size();) {
    if (text[i] == ' ') {
      ++i;
      continue;
    }
    bytes.push_back(
        static_cast<std::uint8_t>(std::stoul(std::string(text.substr(i, 2)), nullptr, 16)));
    i += 2;
  }
  return bytes;
}

/// Every Protocol 2.0 row of the reference table, plus packets built at the edges.
std::vector<Bytes> seed_packets() {
  std::vector<Bytes> seeds;
  for (const char* v : {
           "FF FF FD 00 01 03 00 01 19 4E",
           "FF FF FD 00 01 07 00 55 00 06 04 26 65 5D",
           "FF FF FD 00 FE 03 00 01 31 42",
           "FF FF FD 00 01 07 00 02 84 00 04 00 1D 15",
           "FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0",
           "FF FF FD 00 01 09 00 03 74 00 00 02 00 00 CA 89",
           "FF FF FD 00 01 06 00 03 40 00 01 DB 66",
           "FF FF FD 00 01 04 00 55 00 A1 0C",
           "FF FF FD 00 01 03 00 08 2F 4E",
           "FF FF FD 00 01 0A 00 03 74 00 FF FF FD FD 00 21 E7",
           "FF FF FD 00 17 09 00 55 00 FF FF FD FD 00 F2 DD",
           "FF FF FD 00 16 05 00 55 80 24 96 49",
           "FF FF FD 00 FE 16 00 83 74 00 04 00 01 E8 03 00 00 02 00 08 00 00 03 B8 0B 00 00 13 3F",
           "FF FF FD 00 FE 0A 00 82 84 00 04 00 01 02 03 2A 6C",
           "FF FF FD 00 FE 0A 00 8A 84 00 04 00 01 02 03 1A EC",
           "FF FF FD 00 FE 0A 00 8A 84 00 04 00 03 07 04 20 F2",
           "FF FF FD 00 FE 19 00 55 00 03 A6 00 00 00 84 08 00 07 1F 08 00 00 16 CA 00 04 FF 03 "
           "00 00 D1 9E",
           "FF FF FD 00 FE 0D 00 92 01 90 00 02 00 02 92 00 01 00 1A 05",
       }) {
    seeds.push_back(hex(v));
  }
  Bytes big;
  if (encode_status(9, 0, Bytes(kMaxPacketBytes - kMinPacketBytes - 1, 0x11), big)) {
    seeds.push_back(big);
  }
  const Bytes tricky = hex("FF FF FD FD");
  const FastStatusBlock blocks[] = {{1, 0, tricky}, {2, 0x80, tricky}, {3, 0, tricky}};
  Bytes fast;
  if (encode_fast_sync_status(blocks, fast)) seeds.push_back(fast);
  return seeds;
}

void append(Bytes& to, const Bytes& from) {
  to.insert(to.end(), from.begin(), from.end());
}

/// 1..4 seed packets with garbage between them, then a few random edits.
Bytes make_input(Rng& rng, const std::vector<Bytes>& seeds) {
  Bytes input{rng.byte()};  // control byte: mode and chunking
  for (std::size_t k = 1 + rng.below(4); k > 0; --k) {
    for (std::size_t g = rng.below(3) == 0 ? rng.below(6) : 0; g > 0; --g) {
      input.push_back(rng.below(3) == 0 ? 0xFF : rng.byte());
    }
    append(input, seeds[rng.below(seeds.size())]);
  }
  for (std::size_t m = rng.below(4); m > 0; --m) {
    const std::size_t at = 1 + rng.below(input.size() - 1);
    switch (rng.below(7)) {
      case 0:
        input[at] ^= static_cast<std::uint8_t>(1u << rng.below(8));
        break;
      case 1:
        input[at] = rng.byte();
        break;
      case 2:
        input.insert(input.begin() + static_cast<std::ptrdiff_t>(at), rng.byte());
        break;
      case 3:
        if (input.size() > 2) input.erase(input.begin() + static_cast<std::ptrdiff_t>(at));
        break;
      case 4:
        input.resize(at + 1);
        break;  // truncate
      case 5: {
        // A header with an announced length, to exercise long waits and the size limit.
        const Bytes header{0xFF,
                           0xFF,
                           0xFD,
                           0x00,
                           rng.byte(),
                           rng.byte(),
                           static_cast<std::uint8_t>(rng.below(5))};
        input.insert(input.begin() + static_cast<std::ptrdiff_t>(at), header.begin(), header.end());
        break;
      }
      default: {
        const std::size_t from = 1 + rng.below(input.size() - 1);
        const std::size_t len = rng.below(std::min<std::size_t>(input.size() - from, 64) + 1);
        const Bytes slice(input.begin() + static_cast<std::ptrdiff_t>(from),
                          input.begin() + static_cast<std::ptrdiff_t>(from + len));
        append(input, slice);
        break;
      }
    }
  }
  return input;
}

int run(const Bytes& input) {
  return LLVMFuzzerTestOneInput(input.data(), input.size());
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const std::vector<Bytes> seeds = seed_packets();
  if (args.size() == 2 && args[0] == "--write-seeds") {
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      std::ofstream out(args[1] + "/seed-" + std::to_string(i), std::ios::binary);
      out.put(static_cast<char>(i));  // control byte
      out.write(reinterpret_cast<const char*>(seeds[i].data()),
                static_cast<std::streamsize>(seeds[i].size()));
      if (!out) {
        std::fprintf(stderr, "cannot write %s/seed-%zu\n", args[1].c_str(), i);
        return 1;
      }
    }
    std::printf("wrote %zu seeds to %s\n", seeds.size(), args[1].c_str());
    return 0;
  }
  if (!args.empty()) {
    for (const std::string& path : args) {
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "cannot read %s\n", path.c_str());
        return 1;
      }
      const Bytes input((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      run(input);
      std::printf("%s: ok (%zu bytes)\n", path.c_str(), input.size());
    }
    return 0;
  }

  constexpr int kInputs = 20000;
  Rng rng{20240611};
  std::size_t bytes = 0;
  for (const Bytes& seed : seeds) {
    for (std::uint8_t control = 0; control < 3; ++control) {
      Bytes input{control};
      append(input, seed);
      run(input);
    }
  }
  for (int i = 0; i < kInputs; ++i) {
    const Bytes input = make_input(rng, seeds);
    bytes += input.size();
    run(input);
  }
  std::printf("fuzz smoke: %d inputs (%zu bytes) from %zu seeds, no invariant broken\n", kInputs,
              bytes, seeds.size());
  return 0;
}
