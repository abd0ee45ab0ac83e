// What the screen shows of the gamepads: the input tester overlay and the status bar's pad part,
// against golden files and by role (a pressed button is lit, a warning is a warning).

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "snake/view/console_view.hpp"
#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

PadButtonBinding button(PadButton b, ActionId action, std::string text,
                        PadLayer layer = PadLayer::Base) {
  PadButtonBinding out;
  out.input = {PadInput::Kind::Button, static_cast<int>(b)};
  out.layer = layer;
  out.command.action = action;
  out.action_text = std::move(text);
  return out;
}

PadAxisBinding axis(PadAxis a, AxisControl control, double deadzone, double scale, double expo,
                    bool invert, PadLayer layer = PadLayer::Base) {
  PadAxisBinding out;
  out.input = {PadInput::Kind::Axis, static_cast<int>(a)};
  out.layer = layer;
  out.control = control;
  out.deadzone = deadzone;
  out.scale = scale;
  out.expo = expo;
  out.invert = invert;
  return out;
}

/// A mapping like the shipped default's: deadman on the right shoulder, modifier on the left.
GamepadMapping pad_mapping() {
  GamepadMapping m;
  m.present = true;
  m.deadman = PadInput{PadInput::Kind::Button, static_cast<int>(PadButton::RightShoulder)};
  m.modifier = PadInput{PadInput::Kind::Button, static_cast<int>(PadButton::LeftShoulder)};
  m.buttons = {
      button(PadButton::B, ActionId::MotionEstop, "motion.estop", PadLayer::Both),
      button(PadButton::A, ActionId::MotionArm, "motion.arm"),
      button(PadButton::X, ActionId::MotionStop, "motion.stop"),
      button(PadButton::Y, ActionId::GaitReverse, "gait.reverse"),
      button(PadButton::Start, ActionId::MotionStart, "motion.start"),
      button(PadButton::Back, ActionId::MotionClearFault, "motion.clear_fault"),
      button(PadButton::DpUp, ActionId::UiParamPrev, "ui.param_prev"),
      button(PadButton::DpDown, ActionId::UiParamNext, "ui.param_next"),
      button(PadButton::DpLeft, ActionId::GaitPrev, "gait.prev"),
      button(PadButton::DpRight, ActionId::GaitNext, "gait.next"),
      button(PadButton::Y, ActionId::GaitSet, "gait.set lateral.amplitude_deg 35",
             PadLayer::Modifier),
      button(PadButton::A, ActionId::MotionHome, "motion.home", PadLayer::Modifier),
  };
  m.axes = {
      axis(PadAxis::LeftY, AxisControl::Speed, 0.15, 1.0, 0.3, true),
      axis(PadAxis::RightX, AxisControl::Steer, 0.1, 2.5, 0.0, false),
      axis(PadAxis::RightY, AxisControl::Param, 0.2, 1.0, 0.5, true, PadLayer::Modifier),
  };
  return m;
}

PadState xbox(int id = 0) {
  PadState p;
  p.instance_id = id;
  p.name = "Xbox Wireless Controller";
  p.guid = "030000005e040000130b000011050000";
  p.mapped = true;
  p.power = PadPower::Full;
  return p;
}

PadState raw_pad(int id = 3) {
  PadState p;
  p.instance_id = id;
  p.name = "USB Gamepad";
  p.guid = "03000000790000000600000010010000";
  p.mapped = false;
  p.raw_buttons.assign(10, 0);
  p.raw_axes.assign(4, 0.0);
  p.power = PadPower::Unknown;
  return p;
}

/// A rig with the mapping and one Xbox pad leading, sticks moved, two buttons down.
struct PadRig {
  ViewRig rig;
  UiState ui;

  PadRig() {
    rig.info.gamepad = pad_mapping();
    rig.info.keys.push_back(
        {"J", "ui.input_tester", "show the gamepad tester: live axes and buttons", false});
    ui.overlay = Overlay::InputTester;
    ui.gamepad.enabled = true;
    PadState p = xbox();
    p.axes[static_cast<std::size_t>(PadAxis::LeftY)] = -0.62;
    p.axes[static_cast<std::size_t>(PadAxis::RightX)] = 0.06;  // inside its deadzone
    p.axes[static_cast<std::size_t>(PadAxis::TriggerRight)] = 0.4;
    p.buttons[static_cast<std::size_t>(PadButton::RightShoulder)] = true;
    p.buttons[static_cast<std::size_t>(PadButton::A)] = true;
    p.buttons[static_cast<std::size_t>(PadButton::Guide)] = true;
    ui.gamepad.pads.push_back(p);
    ui.gamepad.active_instance = 0;
    ui.gamepad.deadman_held = true;
  }

  TextCanvas render(int w, int h) const {
    const LoopSnapshot s = sidewinding_snapshot(rig);
    return render_console(rig.info, s, ServoHistory(16), LogBook{}, ui, w, h);
  }
};

int row_index(const TextCanvas& c, std::string_view needle) {
  for (int y = 0; y < c.height(); ++y) {
    if (c.row_text(y).find(needle) != std::string::npos) return y;
  }
  return -1;
}

/// The first row holding `needle`, or "".
std::string row_of_text(const TextCanvas& c, std::string_view needle) {
  const int y = row_index(c, needle);
  return y >= 0 ? c.row_text(y) : std::string();
}

/// The cell column where `needle` starts in row `y`, or -1.
int col_in(const TextCanvas& c, int y, std::string_view needle) {
  const std::string row = c.row_text(y);
  const std::size_t at = row.find(needle);
  if (at == std::string::npos) return -1;
  return text_width(std::string_view(row).substr(0, at));
}

/// The cells of row `y` drawn with `ch` between columns `from` and `to`.
int count_in_row(const TextCanvas& c, int y, char32_t ch, int from = 0, int to = 1 << 20) {
  int n = 0;
  for (int x = std::max(0, from); x < std::min(c.width(), to); ++x) n += c.at(x, y).ch == ch;
  return n;
}

}  // namespace

// ---- The input tester ----------------------------------------------------------------------

TEST_CASE("the input tester shows a pad's axes, buttons and what each does at 80 x 24",
          "[view][gamepad]") {
  const PadRig r;
  const TextCanvas c = r.render(80, 24);
  check_golden("pad_tester_80x24", c.to_text());
  check_fits(c);
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("Xbox Wireless Controller") && Contains("id 0") &&
                       Contains("030000005e040000130b000011050000") && Contains("mapped") &&
                       Contains("battery full") && Contains("LEADS") && Contains("layer 1"));
  // Axes: the value and what the axis drives, with its shaping.
  CHECK_THAT(row_of_text(c, "lefty"),
             Contains("-0.62") && Contains("speed x1.0 expo 0.3 inverted"));
  CHECK_THAT(row_of_text(c, "rightx"), Contains("+0.06") && Contains("steer x2.5"));
  // Buttons: lit while pressed, each with its action; the stop stands out.
  const int a = row_index(c, "motion.arm");
  REQUIRE(a >= 0);
  CHECK(c.at(col_in(c, a, " a ") + 1, a).role == Role::Inverse);
  const int b = row_index(c, "motion.estop");
  REQUIRE(b >= 0);
  CHECK(c.at(col_in(c, b, " b ") + 1, b).role == Role::Normal);
  CHECK(c.at(col_in(c, b, "motion.estop"), b).role == Role::Fault);
  // The deadman and the modifier are marked with their state.
  const int dm = row_index(c, "DEADMAN held");
  REQUIRE(dm >= 0);
  CHECK(c.at(col_in(c, dm, "DEADMAN held"), dm).role == Role::Ok);
  CHECK(c.at(col_in(c, dm, "rightshoulder"), dm).role == Role::Inverse);
  CHECK_THAT(text, Contains("MODIFIER up: layer 1"));
  // An unbound button still lights when pressed (the guide button is down).
  const int nb = row_index(c, "not bound:");
  REQUIRE(nb >= 0);
  CHECK(c.at(col_in(c, nb, "guide"), nb).role == Role::Inverse);
  CHECK(c.at(col_in(c, nb, "misc1"), nb).role == Role::Dim);
  // Every button can be checked: all 21 named.
  for (std::size_t i = 0; i < kPadButtons; ++i) {
    const std::string_view name = pad_button_name(static_cast<PadButton>(i));
    INFO(name);
    CHECK_THAT(text, Contains(std::string(name)));
  }
  CHECK_THAT(text, Contains("J closes"));
}

TEST_CASE("the deadzone drawn on an axis is its binding's, else 0.1", "[view][gamepad]") {
  PadRig r;
  // rightx's binding has a wide deadzone; leftx has none (0.1).
  r.rig.info.gamepad.axes[1].deadzone = 0.5;
  r.ui.gamepad.pads[0].axes[static_cast<std::size_t>(PadAxis::RightX)] = 0.0;
  const TextCanvas c = r.render(120, 40);
  const int left = row_index(c, "leftx"), right = row_index(c, "rightx");
  REQUIRE(left >= 0);
  REQUIRE(right >= 0);
  const int wide = count_in_row(c, right, U'░'), narrow = count_in_row(c, left, U'░');
  INFO(c.row_text(left) << "\n" << c.row_text(right));
  CHECK(narrow >= 2);
  CHECK(wide >= 4 * narrow);
  // A stick inside its deadzone fills dimly in the deadzone's shade; outside it, brightly.
  r.ui.gamepad.pads[0].axes[static_cast<std::size_t>(PadAxis::RightX)] = 0.3;  // < 0.5
  r.ui.gamepad.pads[0].axes[static_cast<std::size_t>(PadAxis::LeftX)] = 0.3;   // > 0.1
  const TextCanvas d = r.render(120, 40);
  CHECK(count_in_row(d, right, U'█') == 0);
  CHECK(count_in_row(d, right, U'▓') > 0);
  CHECK(count_in_row(d, left, U'█') > 0);
  CHECK(d.at(col_in(d, left, "█"), left).role == Role::Ok);
  CHECK(d.at(col_in(d, right, "▓"), right).role == Role::Dim);
}

TEST_CASE("the input tester shows the meanings of the layer in effect", "[view][gamepad]") {
  PadRig r;
  r.ui.gamepad.layer = PadLayer::Modifier;
  r.ui.gamepad.pads[0].buttons[static_cast<std::size_t>(PadButton::LeftShoulder)] = true;
  const TextCanvas c = r.render(100, 30);
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("layer 2 (modifier held)") && Contains("MODIFIER held: layer 2"));
  CHECK_THAT(row_of_text(c, " y "), Contains("gait.set lateral.amplitude_deg 35"));
  CHECK_THAT(row_of_text(c, " a "), Contains("motion.home"));
  CHECK_THAT(row_of_text(c, "motion.estop"), Contains(" b "));  // bound in both layers
  CHECK_THAT(row_of_text(c, "righty"), Contains("param x1.0 expo 0.5 inverted"));
  CHECK_THAT(row_of_text(c, "rightx"), !Contains("steer"));  // base layer only
  // And back in the base layer.
  r.ui.gamepad.layer = PadLayer::Base;
  const TextCanvas b = r.render(100, 30);
  CHECK_THAT(row_of_text(b, " y "), Contains("gait.reverse"));
  CHECK_THAT(row_of_text(b, "righty"), !Contains("param"));
}

TEST_CASE("the input tester says when no pad is connected or gamepads are disabled",
          "[view][gamepad]") {
  PadRig r;
  r.ui.gamepad.pads.clear();
  r.ui.gamepad.active_instance = -1;
  CHECK_THAT(r.render(80, 24).to_text(), Contains("no gamepad connected"));
  r.ui.gamepad.enabled = false;
  const TextCanvas c = r.render(80, 24);
  CHECK_THAT(c.to_text(), Contains("gamepads disabled (--no-joystick)"));
  CHECK(c.at(col_in(c, row_index(c, "gamepads disabled"), "gamepads disabled"),
             row_index(c, "gamepads disabled"))
            .role == Role::Warn);
  // A keymap without a [gamepad] part: the inputs show, and the tester says they do nothing.
  PadRig bare;
  bare.rig.info.gamepad = GamepadMapping{};
  const TextCanvas d = bare.render(80, 24);
  CHECK_THAT(d.to_text(), Contains("no [gamepad] part") && Contains("leftx"));
  check_fits(d);
}

TEST_CASE("a pad SDL has no mapping for shows its raw inputs by index", "[view][gamepad]") {
  PadRig r;
  PadState raw = raw_pad();
  raw.raw_buttons[2] = 1;
  raw.raw_axes[1] = -0.8;
  r.ui.gamepad.pads = {raw};
  r.ui.gamepad.active_instance = -1;
  PadButtonBinding b;
  b.input = {PadInput::Kind::RawButton, 2};
  b.command.action = ActionId::MotionStop;
  b.action_text = "motion.stop";
  r.rig.info.gamepad.buttons.push_back(b);
  PadAxisBinding ax;
  ax.input = {PadInput::Kind::RawAxis, 1};
  ax.control = AxisControl::Speed;
  ax.scale = 0.5;
  r.rig.info.gamepad.axes.push_back(ax);
  const TextCanvas c = r.render(80, 24);
  check_golden("pad_tester_raw_80x24", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("USB Gamepad") && Contains("raw: SDL has no mapping") &&
                       Contains("power unknown") && !Contains("LEADS"));
  CHECK_THAT(row_of_text(c, "axis 1"), Contains("-0.80") && Contains("speed x0.5"));
  const int y = row_index(c, "button 2");
  REQUIRE(y >= 0);
  CHECK_THAT(c.row_text(y), Contains("motion.stop"));
  CHECK(c.at(col_in(c, y, "button 2"), y).role == Role::Inverse);
  CHECK_THAT(text, Contains("button 9") && Contains("axis 3") && !Contains("leftx"));
}

TEST_CASE("two pads: both in full on a large terminal, the one touched in full at 80 x 24",
          "[view][gamepad]") {
  PadRig r;
  PadState second = raw_pad(7);
  r.ui.gamepad.pads.push_back(second);
  const TextCanvas big = r.render(200, 50);
  check_golden("pad_tester_two_200x50", big.to_text());
  check_fits(big);
  CHECK_THAT(big.to_text(), Contains("axis 3") && Contains("lefttrigger"));

  // At 80 x 24 only one fits: the leading one while the other is untouched...
  const TextCanvas small = r.render(80, 24);
  check_fits(small);
  CHECK_THAT(small.to_text(), Contains("lefttrigger") && !Contains("axis 3"));
  CHECK_THAT(row_of_text(small, "USB Gamepad"), Contains("id 7") && Contains("touch it"));
  // ...and the other as soon as the operator touches it, while the first holds its deadman.
  r.ui.gamepad.pads[1].raw_buttons[4] = 1;
  const TextCanvas touched = r.render(80, 24);
  INFO(touched.to_text());
  check_fits(touched);
  CHECK_THAT(touched.to_text(), Contains("axis 3") && !Contains("lefttrigger"));
  CHECK_THAT(row_of_text(touched, "id 0"), Contains("Xbox Wireles") && Contains("LEADS"));
}

TEST_CASE("the input tester fits every terminal size and draws only inside its rectangle",
          "[view][gamepad]") {
  PadRig r;
  r.ui.gamepad.pads.push_back(raw_pad(5));
  r.ui.gamepad.pads.push_back(xbox(9));
  r.ui.gamepad.warning = "pad battery low";
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{
           {80, 24}, {81, 25}, {100, 32}, {120, 40}, {200, 50}, {300, 80}, {80, 60}, {250, 24}}) {
    INFO(w << " x " << h);
    check_fits(r.render(w, h));
  }
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{100, 20}, {30, 6}, {12, 3}, {3, 2}}) {
    TextCanvas c(130, 40);
    c.fill(0, 0, 130, 40, U'#', Role::Dim);
    draw_input_tester(c, 7, 4, w, h, r.rig.info, r.ui);
    for (int y = 0; y < c.height(); ++y) {
      for (int x = 0; x < c.width(); ++x) {
        if (x >= 7 && x < 7 + w && y >= 4 && y < 4 + h) continue;
        INFO(w << " x " << h << " outside at " << x << ", " << y);
        REQUIRE(c.at(x, y).ch == U'#');
      }
    }
  }
}

// ---- The status bar ------------------------------------------------------------------------

TEST_CASE("the status bar names the pad that leads, its deadman, layer and battery",
          "[view][gamepad][header]") {
  PadRig r;
  LoopSnapshot s = sidewinding_snapshot(r.rig);
  make_running(s);
  r.ui.gamepad.layer = PadLayer::Modifier;
  r.ui.gamepad.pads[0].power = PadPower::Low;
  TextCanvas wide(160, 2);
  draw_status_bar(wide, 0, 0, 160, r.rig.info, s, r.ui.gamepad);
  const std::string line = wide.row_text(1);
  INFO(line);
  CHECK_THAT(line, Contains("lead Xbox Wireless") && Contains("deadman held") &&
                       Contains("layer 2") && Contains("battery low"));
  CHECK(wide.at(col_in(wide, 1, "low"), 1).role == Role::Warn);
  CHECK(wide.at(col_in(wide, 1, "held"), 1).role == Role::Ok);
  // Letting go of the deadman while the gait runs is a warning.
  r.ui.gamepad.deadman_held = false;
  TextCanvas up(160, 2);
  draw_status_bar(up, 0, 0, 160, r.rig.info, s, r.ui.gamepad);
  CHECK(up.at(col_in(up, 1, "deadman up") + 8, 1).role == Role::Warn);
  // At 80 columns the essentials stay: who leads, the deadman, the layer, the battery.
  r.ui.gamepad.deadman_held = true;
  const TextCanvas c = r.render(80, 24);
  const std::string narrow = c.row_text(1);
  INFO(narrow);
  CHECK_THAT(narrow, Contains("Xbox Wire") && Contains("held") &&
                         (Contains("layer 2") || Contains("L2")) && Contains("low") &&
                         Contains("stop no"));
  TextCanvas bar(80, 2);
  draw_status_bar(bar, 0, 0, 80, r.rig.info, s, r.ui.gamepad);
  check_golden("status_pad_80", bar.to_text());
}

TEST_CASE("the status bar says the keyboard leads while a pad is connected but idle",
          "[view][gamepad][header]") {
  PadRig r;
  r.ui.gamepad.active_instance = -1;
  r.ui.gamepad.deadman_held = false;
  const LoopSnapshot s = sidewinding_snapshot(r.rig);
  TextCanvas c(160, 2);
  draw_status_bar(c, 0, 0, 160, r.rig.info, s, r.ui.gamepad);
  CHECK_THAT(c.row_text(1),
             Contains("lead keyboard") && !Contains("deadman") && Contains("battery full"));
  // No pad, or gamepads off: nothing about them (the keyboard is all there is).
  for (const bool enabled : {true, false}) {
    GamepadStatus none;
    none.enabled = enabled;
    TextCanvas d(160, 2), e(160, 2);
    draw_status_bar(d, 0, 0, 160, r.rig.info, s, none);
    draw_status_bar(e, 0, 0, 160, r.rig.info, s);
    CHECK(d.to_text() == e.to_text());
  }
}

TEST_CASE("a gamepad warning is in the status bar, whole and prominent, at 80 columns",
          "[view][gamepad][header]") {
  PadRig r;
  LoopSnapshot s = sidewinding_snapshot(r.rig);
  make_running(s);
  s.state = MotionState::Stopping;
  r.ui.gamepad.pads.clear();
  r.ui.gamepad.active_instance = -1;
  r.ui.gamepad.deadman_held = false;
  r.ui.gamepad.warning = "pad disconnected: gait stopping";
  r.ui.overlay = Overlay::None;
  for (const int w : {80, 100, 200}) {
    TextCanvas c(w, 2);
    draw_status_bar(c, 0, 0, w, r.rig.info, s, r.ui.gamepad);
    const int y = 1;
    INFO(c.row_text(y));
    REQUIRE(col_in(c, y, "pad disconnected: gait stopping") >= 0);
    CHECK(c.at(col_in(c, y, "pad disconnected"), y).role == Role::Warn);
    CHECK_THAT(c.row_text(y), Contains("stop ramping"));
  }
  // With a pad leading too, the warning still reads at 80 columns.
  PadRig both;
  both.ui.gamepad.warning = "pad battery low: charge it or plug it in";
  both.ui.gamepad.pads[0].power = PadPower::Low;
  const TextCanvas c = both.render(80, 24);
  INFO(c.row_text(1));
  CHECK_THAT(c.row_text(1), Contains("pad battery low") && Contains("held"));
}
