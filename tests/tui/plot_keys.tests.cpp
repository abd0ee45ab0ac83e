// The strip charts' keys without a terminal: ui.plot shows and hides the pane, ui.plot_signal,
// ui.plot_scale and ui.plot_span change what it shows; none sends anything to the robot, each
// says in a notice what the pane shows, and from the help they act like the other view keys.

#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

#include "snake/tui/key_handler.hpp"

using namespace snake;
using Catch::Matchers::Contains;

namespace {

Binding bind(std::string chord, std::string_view action) {
  std::string error;
  const std::optional<Command> c = make_command(action, {}, error);
  INFO(error);
  REQUIRE(c.has_value());
  Binding b;
  b.chord = std::move(chord);
  b.command = *c;
  b.mode = BindingMode::Toggle;
  b.action_text = std::string(action);
  return b;
}

/// The plot keys as the shipped default keymap binds them, and a few others.
struct Rig {
  RobotModel robot;
  GaitSpec gait;
  ConsoleInfo info;
  Keymap keymap;
  UiState ui;
  LogBook log;
  LoopSnapshot snapshot;
  std::vector<Command> sent;
  std::optional<KeyHandler> keys;

  Rig() {
    for (int n = 0; n < 4; ++n) robot.modules.push_back(ModuleSpec{10 + n, 0.0, 1, -90.0, 90.0});
    gait.name = "sidewinding";
    info.robot = &robot;
    info.sources.push_back(gait_source(gait, {"lateral.amplitude_deg", "lateral.offset_deg"}));
    keymap.name = "test";
    keymap.bindings = {bind("G", "ui.plot"),       bind("y", "ui.plot_signal"),
                       bind("Y", "ui.plot_scale"), bind("U", "ui.plot_span"),
                       bind("?", "ui.help"),       bind("i", "ui.servo_detail"),
                       bind("]", "ui.servo_next"), bind("down", "ui.param_next")};
    snapshot.feedback.assign(4, ServoFeedback{});
    snapshot.goal_deg.assign(4, 0.0);
    snapshot.param_value = {35.0, 2.0};
    snapshot.param_count = 2;
    keys.emplace(KeyOutput{[this](const Command& c) { sent.push_back(c); }, [] {}}, info, keymap,
                 ui, log, ConsoleHooks{});
  }

  void press(const std::string& chord, double t = 0.0, KeyEventType type = KeyEventType::Press) {
    keys->handle(KeyEvent{chord, type, 0}, snapshot, t);
  }
};

}  // namespace

TEST_CASE("ui.plot shows and hides the strip charts and says what they show", "[tui][plot]") {
  Rig rig;
  REQUIRE_FALSE(rig.ui.plot.shown);
  rig.press("]");  // the servo under the cursor: module 1, id 11
  rig.press("G");
  CHECK(rig.ui.plot.shown);
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK_THAT(rig.ui.notice, Contains("angles of servo 1 (id 11)") && Contains("autoscale") &&
                                Contains("last 10 s"));
  rig.press("G", 1.0);
  CHECK_FALSE(rig.ui.plot.shown);
  CHECK(rig.ui.notice == "plot hidden");
  // An auto-repeat of a held G is not a second press.
  rig.press("G", 2.0);
  rig.press("G", 2.1, KeyEventType::Repeat);
  CHECK(rig.ui.plot.shown);
  CHECK(rig.sent.empty());  // the console's own: nothing for the robot
  // The notice goes after a while, as every notice does.
  CHECK(rig.keys->tick(rig.snapshot, 2.0 + KeyHandler::kNoticeS + 0.1));
  CHECK(rig.ui.notice.empty());
}

TEST_CASE("ui.plot_signal cycles the signal sets, ui.plot_scale and ui.plot_span the axes",
          "[tui][plot]") {
  Rig rig;
  rig.press("G");
  const std::vector<std::pair<PlotSignals, std::string>> cycle{
      {PlotSignals::TrackingError, "tracking error of servo 0 (id 10)"},
      {PlotSignals::Current, "current of servo 0"},
      {PlotSignals::Temperature, "temperature of servo 0"},
      {PlotSignals::Parameter, "gait parameter lateral.amplitude_deg"},
      {PlotSignals::Lateness, "loop lateness"},
      {PlotSignals::Angles, "angles of servo 0"}};
  for (const auto& [signals, says] : cycle) {
    rig.press("y");
    CHECK(rig.ui.plot.signals == signals);
    CHECK_THAT(rig.ui.notice, Contains(says));
  }
  // The parameter is the one under the parameter cursor.
  rig.press("down");
  for (int k = 0; k < 4; ++k) rig.press("y");
  REQUIRE(rig.ui.plot.signals == PlotSignals::Parameter);
  CHECK_THAT(rig.ui.notice, Contains("lateral.offset_deg"));

  REQUIRE(rig.ui.plot.autoscale);
  rig.press("Y");
  CHECK_FALSE(rig.ui.plot.autoscale);
  CHECK_THAT(rig.ui.notice, Contains("fixed range"));
  rig.press("Y");
  CHECK(rig.ui.plot.autoscale);

  REQUIRE(rig.ui.plot.span_s == 10.0);
  for (double span : {30.0, 60.0, 10.0, 30.0}) {
    rig.press("U");
    CHECK(rig.ui.plot.span_s == span);
    CHECK_THAT(rig.ui.notice, Contains("last " + std::to_string(static_cast<int>(span)) + " s"));
  }
  CHECK(rig.ui.plot.shown);  // none of them hides the pane
  CHECK(rig.sent.empty());
}

TEST_CASE("the plot settings change while hidden, and the notice says how to show it",
          "[tui][plot]") {
  Rig rig;
  rig.press("y");
  CHECK(rig.ui.plot.signals == PlotSignals::TrackingError);
  CHECK_FALSE(rig.ui.plot.shown);
  CHECK_THAT(rig.ui.notice, Contains("hidden: G shows it"));
}

TEST_CASE("the plot keys act from the help and leave an open detail view open", "[tui][plot]") {
  Rig rig;
  rig.press("?");
  REQUIRE(rig.ui.overlay == Overlay::Help);
  rig.press("G");
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK(rig.ui.plot.shown);
  rig.press("?");
  rig.press("y");
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK(rig.ui.plot.signals == PlotSignals::TrackingError);
  rig.press("i");
  REQUIRE(rig.ui.overlay == Overlay::ServoDetail);
  rig.press("U");
  CHECK(rig.ui.plot.span_s == 30.0);
  CHECK(rig.ui.overlay == Overlay::ServoDetail);
}
