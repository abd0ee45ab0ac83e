// The simulated chain speaking Protocol 1.0: its replies byte by byte, the control-table mapping
// onto the mechanism, BULK_READ's chaining, and the errors of the status byte.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "snake/bus/protocol1.hpp"
#include "snake/sim/servo_chain.hpp"

using namespace snake;
using snake::sim::SimulatedServoChain;

namespace {

SimulatedServoChain p1_chain(const char* model, std::vector<std::uint8_t> ids = {1, 2, 3}) {
  sim::SimulatedServoConfig base;
  base.model = model;
  base.return_delay_2us = 0;
  sim::ChainConfig config = sim::make_chain_config(ids, base);
  config.protocol_version = 1.0;
  return SimulatedServoChain(config);
}

/// Sends `request` and returns the replies' bytes.
std::vector<std::uint8_t> send_and_collect(SimulatedServoChain& chain,
                                           const std::vector<std::uint8_t>& request,
                                           double now_s = 0.0) {
  chain.feed(request, now_s);
  std::vector<std::uint8_t> out;
  while (auto r = chain.pop_reply()) out.insert(out.end(), r->bytes.begin(), r->bytes.end());
  return out;
}

std::vector<dxl1::PacketView> packets(const std::vector<std::uint8_t>& bytes,
                                      std::vector<std::vector<std::uint8_t>>& params) {
  static dxl1::PacketParser parser;
  parser.reset();
  std::vector<dxl1::PacketView> out;
  parser.feed(bytes, [&](const dxl1::PacketView& p) {
    out.push_back(p);
    params.emplace_back(p.params.begin(), p.params.end());
  });
  return out;
}

}  // namespace

TEST_CASE("P1 chain: PING and READ replies, byte by byte", "[sim][protocol1]") {
  SimulatedServoChain chain = p1_chain("ax-12a");
  CHECK(chain.protocol_version() == 1.0);
  CHECK(chain.protocol1_model(0)->model_number == 12);
  std::vector<std::uint8_t> tx;
  dxl1::encode_ping(1, tx);
  CHECK(send_and_collect(chain, tx) ==
        std::vector<std::uint8_t>{0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC});
  tx.clear();
  dxl1::encode_read(2, 0, 3, tx);  // Model Number 12, firmware 46
  const std::uint8_t sum = static_cast<std::uint8_t>(~(2 + 5 + 0 + 12 + 0 + 46) & 0xFF);
  CHECK(send_and_collect(chain, tx) ==
        std::vector<std::uint8_t>{0xFF, 0xFF, 0x02, 0x05, 0x00, 12, 0, 46, sum});
  tx.clear();
  dxl1::encode_ping(dxl1::kBroadcastId, tx);
  CHECK(send_and_collect(chain, tx).empty());  // no broadcast PING in Protocol 1.0
  tx.clear();
  dxl1::encode_ping(9, tx);
  CHECK(send_and_collect(chain, tx).empty());
}

TEST_CASE("P1 chain: AX positions map onto the mechanism: 512 is its centre", "[sim][protocol1]") {
  SimulatedServoChain chain = p1_chain("ax-12a", {1});
  std::vector<std::uint8_t> tx;
  dxl1::encode_read(1, 36, 2, tx);
  std::vector<std::vector<std::uint8_t>> params;
  auto got = packets(send_and_collect(chain, tx), params);
  REQUIRE(got.size() == 1);
  CHECK(dxl1::decode_u16(params[0], 0) == 512);  // the mechanism starts at 2048
  // Torque on and a goal of 768 (+75 deg): the mechanism goes to 2048 + 75 / 0.088 = 2901.
  tx.clear();
  const std::uint8_t on[] = {1};
  const std::uint8_t goal[] = {0x00, 0x03};
  dxl1::encode_write(1, 24, on, tx);
  CHECK(send_and_collect(chain, tx).size() == 6);
  tx.clear();
  dxl1::encode_write(1, 30, goal, tx);
  CHECK(send_and_collect(chain, tx).size() == 6);
  CHECK(chain.servo(1)->goal_position_ticks() == 2901);
  chain.advance(3.0);
  tx.clear();
  dxl1::encode_read(1, 36, 8, tx);
  params.clear();
  got = packets(send_and_collect(chain, tx, 3.0), params);
  REQUIRE(got.size() == 1);
  CHECK(dxl1::decode_u16(params[0], 0) == 768);
  CHECK(params[0][6] == 120);  // 12.0 V
  CHECK(params[0][7] >= 28);   // deg C
}

TEST_CASE("P1 chain: a goal outside the Angle Limits is an angle limit error, not applied",
          "[sim][protocol1]") {
  SimulatedServoChain chain = p1_chain("ax-12a", {1});
  std::vector<std::uint8_t> tx;
  const std::uint8_t limits[] = {0x00, 0x01, 0x00, 0x03};  // CW 256, CCW 768
  dxl1::encode_write(1, 6, limits, tx);
  send_and_collect(chain, tx);
  tx.clear();
  const std::uint8_t goal[] = {0x00, 0x00};
  dxl1::encode_write(1, 30, goal, tx);
  std::vector<std::vector<std::uint8_t>> params;
  const auto got = packets(send_and_collect(chain, tx), params);
  REQUIRE(got.size() == 1);
  CHECK(got[0].error() == dxl1::error_bit::kAngleLimit);
  CHECK(chain.servo(1)->goal_position_ticks() == 2048);
  // A write to a read-only item and an unknown instruction.
  tx.clear();
  dxl1::encode_write(1, 36, goal, tx);
  params.clear();
  CHECK(packets(send_and_collect(chain, tx), params).at(0).error() == dxl1::error_bit::kRange);
  tx.clear();
  dxl1::encode_packet(1, 0x55, {}, tx);
  params.clear();
  CHECK(packets(send_and_collect(chain, tx), params).at(0).error() ==
        dxl1::error_bit::kInstruction);
}

TEST_CASE("P1 chain: the status error byte carries overload and overheating", "[sim][protocol1]") {
  SimulatedServoChain chain = p1_chain("ax-12a", {1});
  chain.servo(1)->inject_hardware_error(0x24);
  std::vector<std::uint8_t> tx;
  dxl1::encode_ping(1, tx);
  std::vector<std::vector<std::uint8_t>> params;
  CHECK(packets(send_and_collect(chain, tx), params).at(0).error() == 0x24);
}

TEST_CASE("P1 chain: SYNC_WRITE reaches every listed servo without replies", "[sim][protocol1]") {
  SimulatedServoChain chain = p1_chain("mx-28");
  std::vector<std::uint8_t> tx;
  const std::uint8_t ids[] = {1, 2, 3};
  const std::uint8_t on[] = {1, 1, 1};
  REQUIRE(dxl1::encode_sync_write(24, 1, ids, on, tx));
  CHECK(send_and_collect(chain, tx).empty());
  for (std::uint8_t id = 1; id <= 3; ++id) CHECK(chain.servo(id)->torque_enabled());
}

TEST_CASE("P1 chain: BULK_READ answers in order and stops at the first silent servo",
          "[sim][protocol1]") {
  SimulatedServoChain chain = p1_chain("mx-28");
  const dxl1::BulkReadEntry entries[] = {{3, 36, 2}, {1, 0, 2}, {2, 43, 1}};
  std::vector<std::uint8_t> tx;
  REQUIRE(dxl1::encode_bulk_read(entries, tx));
  std::vector<std::vector<std::uint8_t>> params;
  auto got = packets(send_and_collect(chain, tx), params);
  REQUIRE(got.size() == 3);
  CHECK(got[0].id == 3);
  CHECK(dxl1::decode_u16(params[0], 0) == 2048);
  CHECK(got[1].id == 1);
  CHECK(dxl1::decode_u16(params[1], 0) == 29);  // MX-28's model number in Protocol 1.0
  CHECK(got[2].id == 2);
  CHECK(params[2].size() == 1);
  chain.faults().silent_ids = {1};
  params.clear();
  got = packets(send_and_collect(chain, tx), params);
  REQUIRE(got.size() == 1);  // id 2 waits for id 1's reply, which never comes
  CHECK(got[0].id == 3);
  // AX servos do not know BULK_READ.
  SimulatedServoChain ax = p1_chain("ax-12a");
  CHECK(send_and_collect(ax, tx).empty());
}

TEST_CASE("P1 chain: a Protocol 2.0 model in a 1.0 chain is refused", "[sim][protocol1]") {
  CHECK_THROWS_AS(p1_chain("xm430-w350"), std::invalid_argument);
}
