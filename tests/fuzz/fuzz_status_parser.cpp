// libFuzzer target for the Protocol 2.0 packet parser. The first input byte picks the Accept mode
// and seeds the chunking; the rest is fed twice, whole and in chunks, and the two runs must agree.
// Every packet handed out is checked against the codec (CRC, sizes, re-encoding round trip) and
// the parser's byte accounting and buffer bound are checked throughout. A broken invariant
// aborts, which libFuzzer and the smoke driver both report as a crash.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <span>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/bus/status_parser.hpp"

using namespace snake::dxl2;

namespace {

void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_status_parser: invariant broken: %s\n", what);
  std::abort();
}

/// A packet copied out of the parser, to compare the whole and the chunked runs.
struct Copy {
  std::uint8_t id;
  Instruction instruction;
  std::vector<std::uint8_t> body;
  std::vector<std::uint8_t> raw;
  bool operator==(const Copy&) const = default;
};

void check_accounting(const StatusParser& parser) {
  const ParserStats& s = parser.stats();
  require(s.bytes_in == s.packet_bytes + s.garbage_bytes + parser.buffered(), "byte accounting");
}

/// Parses `bytes` alone and returns the packets.
std::vector<Copy> reparse(std::span<const std::uint8_t> bytes) {
  std::vector<Copy> out;
  StatusParser parser(Accept::All);
  parser.feed(bytes, [&](const PacketView& p) {
    out.push_back({p.id, p.instruction, {p.body.begin(), p.body.end()}, {}});
  });
  return out;
}

void check_fast_split(const PacketView& p) {
  std::vector<FastStatusBlock> blocks;
  const std::size_t blocks_bytes = p.body.size() + 2;
  for (std::size_t count = 1; count <= 4; ++count) {
    if (blocks_bytes % count != 0 || blocks_bytes / count < 4) continue;
    const std::size_t length = blocks_bytes / count - 4;
    require(split_fast_status(p, length, blocks), "a FAST reply of whole blocks splits");
    require(blocks.size() == count, "FAST block count");
    bool all_ok = true;
    for (const FastStatusBlock& b : blocks) {
      require(b.data.size() == length, "FAST block length");
      require(b.data.data() >= p.body.data() &&
                  b.data.data() + b.data.size() <= p.body.data() + p.body.size(),
              "FAST block data inside the body");
      all_ok = all_ok && b.crc_ok;
    }
    require(blocks.back().crc_ok, "the last FAST block is covered by the packet CRC");
    if (all_ok) {
      // Every CRC matched, so the encoder must reproduce the packet byte for byte.
      std::vector<std::uint8_t> again;
      require(encode_fast_sync_status(blocks, again), "FAST reply re-encodes");
      require(std::equal(again.begin(), again.end(), p.raw.begin(), p.raw.end()),
              "FAST reply re-encodes identically");
    }
  }
  // Lengths that do not fit whole blocks must be refused.
  for (std::size_t length = 0; length < 8; ++length) {
    if (blocks_bytes % (length + 4) == 0) continue;
    require(!split_fast_status(p, length, blocks) && blocks.empty(), "misfit FAST split refused");
  }
}

void check_round_trip(const PacketView& p) {
  std::vector<std::uint8_t> again;
  const bool encoded = p.is_status() ? encode_status(p.id, p.error(), p.params(), again)
                                     : encode_instruction(p.id, p.instruction, p.body, again);
  if (!encoded) {
    // Only possible when canonical stuffing makes the packet longer than the one received.
    require(kMinPacketBytes + p.body.size() + p.body.size() / 3 > kMaxPacketBytes,
            "re-encoding fails only near the size limit");
    return;
  }
  const std::vector<Copy> back = reparse(again);
  require(back.size() == 1, "a re-encoded packet parses as one packet");
  require(back[0].id == p.id && back[0].instruction == p.instruction, "round trip id, inst");
  require(std::equal(back[0].body.begin(), back[0].body.end(), p.body.begin(), p.body.end()),
          "round trip body");
  // When the sender stuffed canonically, the encoder must reproduce its bytes exactly.
  std::vector<std::uint8_t> canonical;
  stuff(p.body, canonical);
  const std::span<const std::uint8_t> sent = p.raw.subspan(kPrefixBytes + 1, p.raw.size() - 10);
  if (std::equal(canonical.begin(), canonical.end(), sent.begin(), sent.end())) {
    require(std::equal(again.begin(), again.end(), p.raw.begin(), p.raw.end()),
            "canonical packet re-encodes identically");
  }
}

void check_packet(const PacketView& p, Accept accept) {
  const std::size_t n = p.raw.size();
  require(n >= kMinPacketBytes && n <= kMaxPacketBytes, "packet size within limits");
  require(std::equal(kHeader.begin(), kHeader.end(), p.raw.begin()), "packet starts at a header");
  require(p.id <= kMaxServoId || p.id == kBroadcastId, "packet id valid");
  require(decode_u16(p.raw, 5) + kPrefixBytes == n, "LEN matches the packet");
  require(crc16(p.raw.first(n - 2)) == decode_u16(p.raw, n - 2), "CRC matches");
  require(p.body.size() + kMinPacketBytes <= n, "body no longer than sent");
  if (accept == Accept::Status) require(p.is_status(), "Status mode yields status packets");
  if (accept == Accept::Instructions) require(!p.is_status(), "Instructions mode yields requests");
  if (p.is_status()) require(!p.body.empty(), "a status packet has its error byte");
  if (p.is_fast_status()) {
    require(p.body.size() + kMinPacketBytes == n, "FAST replies are not unstuffed");
    check_fast_split(p);
  } else {
    check_round_trip(p);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t control = data[0];
  const std::span<const std::uint8_t> input(data + 1, size - 1);
  const auto accept = static_cast<Accept>(control % 3);

  std::vector<Copy> whole_packets;
  StatusParser whole(accept);
  whole.feed(input, [&](const PacketView& p) {
    check_packet(p, accept);
    whole_packets.push_back(
        {p.id, p.instruction, {p.body.begin(), p.body.end()}, {p.raw.begin(), p.raw.end()}});
  });
  check_accounting(whole);
  require(whole.buffered() < kMaxPacketBytes, "buffer bounded");

  // Chunk sizes from a small generator seeded by the control byte: 1..64 bytes, sometimes large.
  std::vector<Copy> chunked_packets;
  StatusParser chunked(accept);
  std::uint32_t state = 0x9E3779B9u ^ control;
  std::span<const std::uint8_t> rest = input;
  while (!rest.empty()) {
    state = state * 1664525u + 1013904223u;
    const std::size_t want = (state >> 28) == 0 ? 4096 : 1 + ((state >> 16) & 63);
    const std::size_t n = std::min(rest.size(), want);
    chunked.feed(rest.first(n), [&](const PacketView& p) {
      chunked_packets.push_back(
          {p.id, p.instruction, {p.body.begin(), p.body.end()}, {p.raw.begin(), p.raw.end()}});
    });
    rest = rest.subspan(n);
    check_accounting(chunked);
    require(chunked.buffered() < kMaxPacketBytes, "buffer bounded while chunked");
  }

  require(whole_packets == chunked_packets, "chunking does not change the packets");
  const ParserStats& a = whole.stats();
  const ParserStats& b = chunked.stats();
  require(a.packets == b.packets && a.garbage_bytes == b.garbage_bytes &&
              a.crc_errors == b.crc_errors && a.bad_lengths == b.bad_lengths &&
              a.skipped_packets == b.skipped_packets && whole.buffered() == chunked.buffered(),
          "chunking does not change the statistics");

  // The pop interface sees the same packets as feed().
  StatusParser pop(accept);
  std::size_t popped = 0;
  rest = input;
  while (!rest.empty()) {
    rest = rest.subspan(pop.push(rest));
    while (const std::optional<PacketView> p = pop.next()) {
      require(popped < whole_packets.size(), "pop yields no extra packet");
      require(std::equal(p->raw.begin(), p->raw.end(), whole_packets[popped].raw.begin(),
                         whole_packets[popped].raw.end()),
              "pop yields the same packets");
      ++popped;
    }
  }
  require(popped == whole_packets.size(), "pop yields every packet");
  pop.reset();
  require(pop.buffered() == 0, "reset empties the buffer");
  check_accounting(pop);

  // Stuffing is invertible on arbitrary bytes.
  std::vector<std::uint8_t> stuffed;
  std::vector<std::uint8_t> plain;
  stuff(input, stuffed);
  unstuff(stuffed, plain);
  require(std::equal(plain.begin(), plain.end(), input.begin(), input.end()), "unstuff(stuff)");
  return 0;
}
