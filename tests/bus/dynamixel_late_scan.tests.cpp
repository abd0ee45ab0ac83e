// Replies that come late in the start-up scan (a loaded machine, a USB adapter's latency timer):
// a reply that arrives after its read was asked again must never pass for the answer of the
// servo's next read. On simulated servos through the real codec, on virtual time.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bus_wire.hpp"

using namespace snake;
using namespace snake::bus_test;
using Catch::Matchers::Contains;

namespace {

namespace xs = dxl2::xseries;

/// Whether `request` is a READ to `id` whose range covers `address`.
bool reads(std::span<const std::uint8_t> request, std::uint8_t id, std::uint16_t address) {
  if (request.size() < 14 || request[4] != id ||
      request[7] != static_cast<std::uint8_t>(dxl2::Instruction::Read)) {
    return false;
  }
  const unsigned from = request[8] | (request[9] << 8U);
  const unsigned length = request[10] | (request[11] << 8U);
  return from <= address && address < from + length;
}

/// The READs of `address` to `id` get their replies late: the first `late_s[0]`, the second
/// `late_s[1]`, ...; every other request is answered at once. Counts the READs of it the bus
/// sent, for the test to see that the late reply really made the bus ask again.
struct LateReads {
  std::uint8_t id;
  std::uint16_t address;
  std::vector<double> late_s;
  std::size_t asked = 0;

  void install(Wire& wire) {
    wire.before_request = [this, &wire](std::span<const std::uint8_t> request) {
      const bool target = reads(request, id, address);
      wire.chain.faults().extra_latency_s = target && asked < late_s.size() ? late_s[asked] : 0.0;
      if (target) ++asked;
    };
  }
};

}  // namespace

TEST_CASE("A scan read answered late is not taken for the servo's next read", "[bus][late]") {
  // Later than one reply timeout of the quick scan (its 3 ms margin plus wire and Return Delay
  // Time), sooner than two: the read times out, is asked again, and the late reply answers the
  // second request, while the servo's reply to that second request is still on its way when the
  // bus asks the next item.
  const DynamixelBusOptions options;
  const double late_s = 1.6 * options.reply_margin_s;
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r), options);
  // All four servos as at power on: torque off, position mode.
  for (std::uint8_t id = 1; id <= 4; ++id) REQUIRE_FALSE(rig.servo(id).torque_enabled());

  SECTION("Operating Mode (3) late: it must not pass for Torque Enable") {
    LateReads late{3, xs::kOperatingMode.address, {late_s}};
    late.install(rig.wire);
    const ScanReport scan = rig.bus.open();
    REQUIRE(late.asked >= 2);  // the late reply made the scan ask again
    REQUIRE(scan.all_found());
    REQUIRE(scan.servos.size() == 4);
    for (std::size_t m = 0; m < 4; ++m) {
      INFO("module " << m);
      CHECK(scan.servos[m].torque != 1);
      CHECK_FALSE(rig.bus.feedback()[m].torque_enabled);
    }
    CHECK(scan.servos[2].torque == 0);  // a late reply costs nothing: asked again, answered
    CHECK_THAT(findings(scan), !Contains("holding"));
    CHECK_FALSE(scan.blocks_arming());
    CHECK_FALSE(rig.servo(3).torque_enabled());
  }

  SECTION("Return Delay Time late: it must not pass for Operating Mode") {
    // Return Delay Time 0, taken for Operating Mode, would say current mode (0).
    const std::uint8_t zero = 0;
    for (std::uint8_t id = 1; id <= 4; ++id) {
      REQUIRE(rig.servo(id).write(xs::kReturnDelayTime.address,
                                  std::span<const std::uint8_t>(&zero, 1)) == 0);
    }
    LateReads late{3, xs::kReturnDelayTime.address, {late_s}};
    late.install(rig.wire);
    const ScanReport scan = rig.bus.open();
    REQUIRE(late.asked >= 2);
    REQUIRE(scan.all_found());
    CHECK_THAT(findings(scan), !Contains("not in position mode"));
    CHECK_THAT(findings(scan), !Contains("holding"));
    for (std::size_t m = 0; m < 4; ++m) CHECK(scan.servos[m].torque == 0);
    CHECK_FALSE(scan.blocks_arming());
    // Nothing to write to the EEPROM of a servo already in position mode.
    REQUIRE(rig.bus.configure().ok());
    const auto mode_writes = std::count_if(
        rig.wire.written.begin(), rig.wire.written.end(), [](const std::vector<std::uint8_t>& p) {
          return p.size() > 10 && p[7] == static_cast<std::uint8_t>(dxl2::Instruction::Write) &&
                 (p[8] | (p[9] << 8U)) == xs::kOperatingMode.address;
        });
    CHECK(mode_writes == 0);
  }
}

TEST_CASE("A late reply of the Indirect Address read is not taken for the mapping's read-back",
          "[bus][late]") {
  // Servo 3 is not mapped yet: configure reads its Indirect Address, writes the compact layout
  // and reads it back. The first read's reply comes late (it is asked again and that late reply
  // answers), and the servo's answer to the second request comes later still: the write's
  // acknowledgements queue behind it, so the write is asked three times in vain (the servo did
  // take it), and that old answer, the unmapped layout, arrives during the read-back: from about
  // 12 ms on, it lands in the read-back's window; up to 20 ms the read-back's own reply still
  // comes within its three tries.
  const DynamixelBusOptions options;
  const double first_s = 1.6 * options.reply_margin_s;
  const double second_s = GENERATE(range(4, 21)) * 1e-3;
  INFO("second reply " << second_s * 1e3 << " ms late");
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r), options);
  REQUIRE(rig.bus.open().all_found());
  LateReads late{3, xs::kIndirectAddress1.address, {first_s, second_s}};
  late.install(rig.wire);
  rig.bus.configure();
  REQUIRE(late.asked >= 3);  // read, asked again, read back
  // The servo holds the layout written (the write's acknowledgements were only late): a
  // read-back that says otherwise took the old reply for its own.
  CHECK(rig.bus.using_compact_feedback());
}
