// The gamepad mapper on synthetic pad samples in virtual time: edges, the leading pad, the
// deadman and its lease, hotplug, the modifier layer, the stop, and the axes' shaping and rates.

#include "snake/input/gamepad_mapper.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace snake;
using Catch::Matchers::WithinAbs;

namespace {

PadInput button(PadButton b) {
  return {PadInput::Kind::Button, static_cast<int>(b)};
}

Command action(ActionId id) {
  Command c;
  c.action = id;
  return c;
}

PadButtonBinding bind(PadInput in, ActionId id, PadLayer layer = PadLayer::Base) {
  PadButtonBinding b;
  b.input = in;
  b.command = action(id);
  b.layer = layer;
  return b;
}

PadAxisBinding axis(PadInput in, AxisControl control, PadLayer layer = PadLayer::Base) {
  PadAxisBinding a;
  a.input = in;
  a.control = control;
  a.layer = layer;
  a.deadzone = 0.0;
  return a;
}

/// The common layout: deadman LB, modifier RB, a start, b stop (both layers), x gentle stop,
/// dpup param_prev (base) / param_increase (modifier), raw button 3 gait.next, leftx steer.
GamepadMapping layout() {
  GamepadMapping m;
  m.present = true;
  m.deadman = button(PadButton::LeftShoulder);
  m.modifier = button(PadButton::RightShoulder);
  m.buttons = {bind(button(PadButton::A), ActionId::MotionStart),
               bind(button(PadButton::B), ActionId::MotionEstop, PadLayer::Both),
               bind(button(PadButton::X), ActionId::MotionStop),
               bind(button(PadButton::Y), ActionId::MotionArm),
               bind(button(PadButton::DpUp), ActionId::UiParamPrev),
               bind(button(PadButton::DpUp), ActionId::UiParamIncrease, PadLayer::Modifier),
               bind({PadInput::Kind::RawButton, 3}, ActionId::GaitNext)};
  m.axes = {axis({PadInput::Kind::Axis, static_cast<int>(PadAxis::LeftX)}, AxisControl::Steer)};
  return m;
}

PadState pad(int id, bool mapped = true) {
  PadState p;
  p.instance_id = id;
  p.name = "pad " + std::to_string(id);
  p.mapped = mapped;
  p.raw_buttons.assign(12, 0);
  p.raw_axes.assign(6, 0.0);
  return p;
}

PadState& hold(PadState& p, PadButton b, bool down = true) {
  p.buttons[static_cast<std::size_t>(b)] = down;
  return p;
}

/// The mapper driven at 100 Hz of virtual time.
struct Driver {
  GamepadMapper mapper;
  double t = 0.0;
  explicit Driver(const GamepadMapping& m = layout()) : mapper(m) {}
  std::vector<Command> update(const std::vector<PadState>& pads, double dt = 0.01) {
    t += dt;
    std::vector<Command> out;
    mapper.update(pads, t, out);
    return out;
  }
  const GamepadStatus& status() const { return mapper.status(); }
};

std::vector<ActionId> actions(const std::vector<Command>& cs) {
  std::vector<ActionId> out;
  for (const Command& c : cs) out.push_back(c.action);
  return out;
}

bool is_release(const Command& c) {
  return c.action == ActionId::MotionStart && c.released;
}

/// Makes pad `p` lead: deadman pressed (and kept down) in one update.
void lead(Driver& d, PadState& p) {
  d.update({p});  // seen once with nothing down: its baseline
  hold(p, PadButton::LeftShoulder);
  d.update({p});
  REQUIRE(d.status().active_instance == p.instance_id);
  REQUIRE(d.status().deadman_held);
}

}  // namespace

TEST_CASE("A pad leads only once it presses its deadman", "[input][gamepad]") {
  Driver d;
  PadState p = pad(7);
  CHECK(d.update({p}).empty());
  CHECK(d.status().active_instance == -1);
  hold(p, PadButton::Y);
  CHECK(d.update({p}).empty());  // y before the pad leads: nothing
  hold(p, PadButton::Y, false);
  hold(p, PadButton::LeftShoulder);
  CHECK(d.update({p}).empty());  // the deadman alone sends nothing
  CHECK(d.status().active_instance == 7);
  CHECK(d.status().deadman_held);
  hold(p, PadButton::Y);
  CHECK(actions(d.update({p})) == std::vector<ActionId>{ActionId::MotionArm});
  CHECK(d.update({p}).empty());  // still down: not a new press
}

TEST_CASE("Named buttons need SDL's layout, raw buttons work on any pad", "[input][gamepad]") {
  Driver d;
  PadState p = pad(1, /*mapped=*/false);
  p.raw_buttons[4] = 1;  // LB is not known to SDL here: the deadman is a named button
  d.update({p});
  hold(p, PadButton::LeftShoulder);
  d.update({p});
  CHECK(d.status().active_instance == -1);  // an unmapped pad's named buttons read up

  GamepadMapping raw = layout();
  raw.deadman = PadInput{PadInput::Kind::RawButton, 4};
  Driver r(raw);
  PadState q = pad(2, false);
  r.update({q});
  q.raw_buttons[4] = 1;
  r.update({q});
  REQUIRE(r.status().active_instance == 2);
  q.raw_buttons[3] = 1;
  CHECK(actions(r.update({q})) == std::vector<ActionId>{ActionId::GaitNext});
  hold(q, PadButton::Y);  // named: ignored on an unmapped pad
  CHECK(r.update({q}).empty());
}

TEST_CASE("The modifier switches a button to its second meaning", "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  CHECK(d.status().layer == PadLayer::Base);
  hold(p, PadButton::DpUp);
  CHECK(actions(d.update({p})) == std::vector<ActionId>{ActionId::UiParamPrev});
  hold(p, PadButton::DpUp, false);
  hold(p, PadButton::RightShoulder);
  CHECK(d.update({p}).empty());
  CHECK(d.status().layer == PadLayer::Modifier);
  hold(p, PadButton::DpUp);
  CHECK(actions(d.update({p})) == std::vector<ActionId>{ActionId::UiParamIncrease});
  // A base-only binding does nothing in the modifier layer.
  hold(p, PadButton::X);
  CHECK(d.update({p}).empty());
}

TEST_CASE("The stop acts first, in every layer, without the deadman, from any pad",
          "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  d.update({p});
  hold(p, PadButton::B);  // no pad leads yet, no deadman
  std::vector<Command> out = d.update({p});
  REQUIRE(actions(out) == std::vector<ActionId>{ActionId::MotionEstop});

  hold(p, PadButton::B, false);
  lead(d, p);
  hold(p, PadButton::RightShoulder);
  d.update({p});
  REQUIRE(d.status().layer == PadLayer::Modifier);
  hold(p, PadButton::DpUp);
  hold(p, PadButton::B);  // pressed with another button in the same poll: the stop comes first
  out = d.update({p});
  REQUIRE(out.size() == 2);
  CHECK(out[0].action == ActionId::MotionEstop);
  CHECK(out[1].action == ActionId::UiParamIncrease);

  // A second pad that does not lead still stops.
  PadState other = pad(2);
  d.update({p, other});
  hold(other, PadButton::B);
  CHECK(actions(d.update({p, other})) == std::vector<ActionId>{ActionId::MotionEstop});
  CHECK(d.status().active_instance == 1);
}

TEST_CASE("Start needs the deadman, held, it renews the lease, let go, the release comes at once",
          "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  hold(p, PadButton::LeftShoulder, false);
  d.update({p});
  hold(p, PadButton::A);  // start without the deadman: refused, said
  CHECK(d.update({p}).empty());
  CHECK(d.status().warning == "motion.start ignored: hold the deadman");
  hold(p, PadButton::A, false);
  d.update({p});

  hold(p, PadButton::LeftShoulder);
  d.update({p});
  hold(p, PadButton::A);
  std::vector<Command> out = d.update({p});
  REQUIRE(out.size() == 1);
  CHECK(out[0].action == ActionId::MotionStart);
  CHECK(out[0].held);
  CHECK_FALSE(out[0].released);
  CHECK(d.status().motion_held);

  // One second with the deadman held: a held start at least every kDeadmanRenewS.
  double last = d.t;
  double longest_gap = 0.0;
  for (int i = 0; i < 100; ++i) {
    out = d.update({p});
    for (const Command& c : out) {
      REQUIRE(c.action == ActionId::MotionStart);
      CHECK(c.held);
      CHECK_FALSE(c.released);
      longest_gap = std::max(longest_gap, d.t - last);
      last = d.t;
    }
  }
  CHECK(longest_gap <= kDeadmanRenewS + 1e-9);
  CHECK(d.t - last <= kDeadmanRenewS + 1e-9);

  hold(p, PadButton::LeftShoulder, false);
  out = d.update({p});
  REQUIRE(out.size() == 1);
  CHECK(is_release(out[0]));
  CHECK_FALSE(d.status().motion_held);
  CHECK_FALSE(d.status().deadman_held);
  // Nothing more: and a fresh deadman press alone does not restart.
  CHECK(d.update({p}).empty());
  hold(p, PadButton::LeftShoulder);
  for (int i = 0; i < 20; ++i) CHECK(d.update({p}).empty());
}

TEST_CASE("The pad's own stop ends the renewals while the deadman stays held", "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  hold(p, PadButton::A);
  d.update({p});
  hold(p, PadButton::X);
  CHECK(actions(d.update({p})) == std::vector<ActionId>{ActionId::MotionStop});
  for (int i = 0; i < 20; ++i) CHECK(d.update({p}).empty());
  hold(p, PadButton::LeftShoulder, false);
  CHECK(d.update({p}).empty());  // nothing held any more: no release either
}

TEST_CASE("Told the loop stopped, the mapper never restarts it with a renewal",
          "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  d.mapper.observe_motion(MotionState::Armed);
  hold(p, PadButton::A);
  CHECK(d.update({p}).size() == 1);             // the start
  d.mapper.observe_motion(MotionState::Armed);  // the loop has not ticked yet
  d.update({p});
  d.mapper.observe_motion(MotionState::Running);
  bool renewed = false;
  for (int i = 0; i < 10; ++i) renewed = renewed || !d.update({p}).empty();
  CHECK(renewed);
  // The keyboard's stop: the loop is stopping; the deadman stays held.
  d.mapper.observe_motion(MotionState::Stopping);
  for (int i = 0; i < 30; ++i) CHECK(d.update({p}).empty());
  d.mapper.observe_motion(MotionState::Armed);
  for (int i = 0; i < 30; ++i) CHECK(d.update({p}).empty());
  CHECK_FALSE(d.status().motion_held);
}

TEST_CASE("A start refused while disarmed does not start the gait when it is armed later",
          "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  d.mapper.observe_motion(MotionState::Disarmed);
  hold(p, PadButton::A);
  CHECK(d.update({p}).size() == 1);  // sent; the loop refuses it
  for (int i = 0; i < 10; ++i) CHECK(d.update({p}).empty());
  d.mapper.observe_motion(MotionState::Armed);  // armed from the keyboard
  for (int i = 0; i < 30; ++i) CHECK(d.update({p}).empty());
}

TEST_CASE("A disconnect while moving releases at once, a reconnect needs a fresh deadman press",
          "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  hold(p, PadButton::A);
  d.update({p});
  d.update({p});
  std::vector<Command> out = d.update({});
  REQUIRE(out.size() == 1);
  CHECK(is_release(out[0]));
  CHECK(d.status().active_instance == -1);
  CHECK(d.status().warning == "pad disconnected: gait stopping");
  CHECK(d.status().pads.empty());

  // Back (a new instance id), the deadman already held: it does not lead, nothing starts.
  PadState back = pad(2);
  hold(back, PadButton::LeftShoulder);
  hold(back, PadButton::A);
  for (int i = 0; i < 10; ++i) CHECK(d.update({back}).empty());
  CHECK(d.status().active_instance == -1);
  CHECK_FALSE(d.status().deadman_held);
  // Let go and press again: it leads.
  hold(back, PadButton::LeftShoulder, false);
  hold(back, PadButton::A, false);
  d.update({back});
  hold(back, PadButton::LeftShoulder);
  d.update({back});
  CHECK(d.status().active_instance == 2);
  CHECK(d.status().deadman_held);
  // The warning lapses.
  for (int i = 0; i < 400; ++i) d.update({back});
  CHECK(d.status().warning.empty());
}

TEST_CASE("A disconnect while not moving sends nothing", "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  CHECK(d.update({}).empty());
  CHECK(d.status().warning == "pad disconnected");
}

TEST_CASE("Two pads: the first to press its deadman leads, the other is ignored",
          "[input][gamepad]") {
  Driver d;
  PadState one = pad(1);
  PadState two = pad(2);
  d.update({one, two});
  hold(two, PadButton::LeftShoulder);
  d.update({one, two});
  CHECK(d.status().active_instance == 2);
  hold(one, PadButton::LeftShoulder);
  hold(one, PadButton::A);
  hold(one, PadButton::Y);
  CHECK(d.update({one, two}).empty());  // pad 1 does not lead
  CHECK(d.status().active_instance == 2);
  // Pad 2 goes: pad 1, deadman still down, leads only after a fresh press.
  d.update({one});
  CHECK(d.status().active_instance == -1);
  hold(one, PadButton::LeftShoulder, false);
  d.update({one});
  hold(one, PadButton::LeftShoulder);
  d.update({one});
  CHECK(d.status().active_instance == 1);

  // Both pressing in the same poll: the first in connection order leads.
  Driver both;
  PadState a = pad(5);
  PadState b = pad(6);
  both.update({a, b});
  hold(a, PadButton::LeftShoulder);
  hold(b, PadButton::LeftShoulder);
  both.update({a, b});
  CHECK(both.status().active_instance == 5);
}

TEST_CASE("Axis shaping: deadzone, rescale, expo, invert, scale, NaN", "[input][gamepad]") {
  PadAxisBinding b;
  b.deadzone = 0.2;
  b.expo = 0.0;
  CHECK(shape_axis(b, 0.2) == 0.0);
  CHECK(shape_axis(b, -0.15) == 0.0);
  CHECK_THAT(shape_axis(b, 0.6), WithinAbs(0.5, 1e-12));  // (0.6-0.2)/0.8
  CHECK_THAT(shape_axis(b, -1.0), WithinAbs(-1.0, 1e-12));
  CHECK_THAT(shape_axis(b, 1.5), WithinAbs(1.0, 1e-12));  // clamped travel
  b.expo = 1.0;
  CHECK_THAT(shape_axis(b, 0.6), WithinAbs(0.125, 1e-12));
  b.expo = 0.5;
  CHECK_THAT(shape_axis(b, 0.6), WithinAbs(0.5 * 0.5 + 0.5 * 0.125, 1e-12));
  CHECK_THAT(shape_axis(b, -0.6), WithinAbs(-(0.5 * 0.5 + 0.5 * 0.125), 1e-12));
  b.invert = true;
  b.scale = 2.0;
  CHECK_THAT(shape_axis(b, 0.6), WithinAbs(-2.0 * (0.25 + 0.0625), 1e-12));
  CHECK(shape_axis(b, std::numeric_limits<double>::quiet_NaN()) == 0.0);
  CHECK(shape_axis(b, std::numeric_limits<double>::infinity()) == 0.0);
}

namespace {

/// Steps each action got in `seconds` of updates with leftx at `value`.
std::vector<ActionId> run_axis(Driver& d, PadState& p, double value, double seconds) {
  std::vector<ActionId> got;
  p.axes[static_cast<std::size_t>(PadAxis::LeftX)] = value;
  const int n = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i < n; ++i) {
    for (ActionId a : actions(d.update({p}))) got.push_back(a);
  }
  return got;
}

}  // namespace

TEST_CASE("An axis steps at a rate proportional to its deflection, the first step at once",
          "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  std::vector<ActionId> got = run_axis(d, p, 1.0, 0.01);
  CHECK(got == std::vector<ActionId>{ActionId::SteerRight});  // at once
  got = run_axis(d, p, 1.0, 0.99);
  CHECK(got.size() == 9);  // 10 per second at full deflection
  got = run_axis(d, p, 0.0, 0.5);
  CHECK(got.empty());
  got = run_axis(d, p, -0.5, 1.0);
  CHECK((got.size() == 5 || got.size() == 6));  // 1 at once, then 5 per second
  for (ActionId a : got) CHECK(a == ActionId::SteerLeft);
  // Without the deadman the axis does nothing.
  hold(p, PadButton::LeftShoulder, false);
  CHECK(run_axis(d, p, 1.0, 1.0).empty());
}

TEST_CASE("A NaN axis reads 0 and is counted", "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  lead(d, p);
  const std::uint64_t before = d.status().nan_axis_values;
  CHECK(run_axis(d, p, std::numeric_limits<double>::quiet_NaN(), 0.1).empty());
  CHECK(d.status().nan_axis_values == before + 10);
}

TEST_CASE("An axis bound in the modifier layer acts only with the modifier held, raw axes",
          "[input][gamepad]") {
  GamepadMapping m = layout();
  m.axes = {axis({PadInput::Kind::RawAxis, 2}, AxisControl::Speed, PadLayer::Modifier)};
  m.axes[0].invert = true;  // stick up (negative) is faster
  PadState p = pad(1, /*mapped=*/false);
  m.deadman = PadInput{PadInput::Kind::RawButton, 4};
  Driver r(m);
  r.update({p});
  p.raw_buttons[4] = 1;
  r.update({p});
  REQUIRE(r.status().active_instance == 1);
  p.raw_axes[2] = -1.0;
  CHECK(r.update({p}).empty());  // base layer: no axis bound
  m.modifier = PadInput{PadInput::Kind::RawButton, 5};
  Driver rm(m);
  PadState q = pad(2, false);
  rm.update({q});
  q.raw_buttons[4] = 1;
  q.raw_buttons[5] = 1;
  rm.update({q});
  q.raw_axes[2] = -1.0;
  CHECK(actions(rm.update({q})) == std::vector<ActionId>{ActionId::GaitFaster});
  q.raw_axes[2] = 1.0;
  CHECK(actions(rm.update({q})) == std::vector<ActionId>{ActionId::GaitSlower});
}

TEST_CASE("A low battery on the leading pad is a warning", "[input][gamepad]") {
  Driver d;
  PadState p = pad(1);
  p.power = PadPower::Low;
  d.update({p});
  CHECK(d.status().warning.empty());  // not leading: not its warning
  hold(p, PadButton::LeftShoulder);
  d.update({p});
  CHECK(d.status().warning == "pad battery low");
  p.power = PadPower::Empty;
  d.update({p});
  CHECK(d.status().warning == "pad battery empty");
  p.power = PadPower::Wired;
  d.update({p});
  CHECK(d.status().warning.empty());
}

TEST_CASE("Without a deadman no pad leads, but the stop still acts", "[input][gamepad]") {
  GamepadMapping m = layout();
  m.deadman.reset();
  Driver d(m);
  PadState p = pad(1);
  d.update({p});
  hold(p, PadButton::LeftShoulder);
  hold(p, PadButton::Y);
  CHECK(d.update({p}).empty());
  CHECK(d.status().active_instance == -1);
  hold(p, PadButton::B);
  CHECK(actions(d.update({p})) == std::vector<ActionId>{ActionId::MotionEstop});
}

TEST_CASE("The sequence gates that set the robot moving need the deadman, abort never does",
          "[input][gamepad]") {
  GamepadMapping m = layout();
  m.buttons.push_back(bind(button(PadButton::Y), ActionId::SequenceNext, PadLayer::Modifier));
  m.buttons.push_back(bind(button(PadButton::Back), ActionId::SequenceBack, PadLayer::Modifier));
  m.buttons.push_back(bind(button(PadButton::RightStick), ActionId::SequencePause));
  m.buttons.push_back(
      bind(button(PadButton::RightStick), ActionId::SequenceAbort, PadLayer::Modifier));
  Driver d(m);
  PadState p = pad(1);
  lead(d, p);
  hold(p, PadButton::LeftShoulder, false);
  d.update({p});
  // Without the deadman: next, back and pause are refused and said; abort goes out.
  const auto press = [&](PadButton b, bool modifier) {
    hold(p, PadButton::RightShoulder, modifier);
    d.update({p});
    hold(p, b);
    std::vector<Command> out = d.update({p});
    hold(p, b, false);
    d.update({p});
    return actions(out);
  };
  using Ids = std::vector<ActionId>;
  CHECK(press(PadButton::Y, true).empty());
  CHECK(d.status().warning == "sequence.next ignored: hold the deadman");
  CHECK(press(PadButton::Back, true).empty());
  CHECK(press(PadButton::RightStick, false).empty());
  CHECK(press(PadButton::RightStick, true) == Ids{ActionId::SequenceAbort});
  // With it: all four.
  hold(p, PadButton::LeftShoulder);
  d.update({p});
  CHECK(press(PadButton::Y, true) == Ids{ActionId::SequenceNext});
  CHECK(press(PadButton::Back, true) == Ids{ActionId::SequenceBack});
  CHECK(press(PadButton::RightStick, false) == Ids{ActionId::SequencePause});
  CHECK(press(PadButton::RightStick, true) == Ids{ActionId::SequenceAbort});
}
