// The teach-in screen: what the robot does, the pose a capture takes, the keyframes, the keys.

#include <algorithm>
#include <cmath>
#include <string>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

/// Whole degrees, space-separated, as many as fit `w` cells (the rest an ellipsis).
std::string angles_text(const std::vector<double>& angles, int w, std::string_view ellipsis) {
  std::string out;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double a = angles[i];
    const std::string v =
        std::isfinite(a) ? view::integer(static_cast<long long>(std::lround(a))) : "?";
    const std::string next = view::cat({out, out.empty() ? "" : " ", v});
    const bool last = i + 1 == angles.size();
    const int need = text_width(next) + (last ? 0 : 1 + text_width(ellipsis));
    if (need > w && !(last && text_width(next) <= w)) {
      return view::cat({out, out.empty() ? "" : " ", ellipsis});
    }
    out = next;
  }
  return out;
}

std::string chord_or(const ConsoleInfo& info, std::string_view action) {
  const std::string_view c = view::chord_for(info, action);
  return std::string(c.empty() ? action : c);
}

/// What the robot does now and what the operator can do with it.
std::pair<std::string, Role> robot_line(const ConsoleInfo& info, const LoopSnapshot& s) {
  const std::string prev = chord_or(info, "ui.servo_prev");
  const std::string next = chord_or(info, "ui.servo_next");
  const std::string down = chord_or(info, "servo.jog_down");
  const std::string up = chord_or(info, "servo.jog_up");
  switch (s.state) {
    case MotionState::Disarmed:
      return {view::cat({"DISARMED, limp: shape it by hand, enter captures it (",
                         chord_or(info, "motion.arm"), " arms to hold it)"}),
              Role::Normal};
    case MotionState::Armed:
      if (s.blending) return {"ARMED, moving to a pose: wait until it holds", Role::Warn};
      return {view::cat({"ARMED, holding: ", prev, "/", next, " pick a joint, ", down, "/", up,
                         " jog it, enter captures the held pose"}),
              Role::Ok};
    case MotionState::Running:
      return {view::cat({"RUNNING: playing back; ", chord_or(info, "motion.stop"), " stops"}),
              Role::Warn};
    case MotionState::Stopping:
      return {"STOPPING: coming to rest", Role::Warn};
    case MotionState::Fault:
    case MotionState::EStop:
      return {view::cat({view::state_word(s.state), ": ", chord_or(info, "motion.clear_fault"),
                         " clears it; enter captures what the servos read"}),
              Role::Fault};
  }
  return {"", Role::Normal};
}

std::string seconds(double s) {
  return view::fixed(s, 1);
}

/// The teach-in keys, broken into lines of `w` cells between keys, never inside one.
std::vector<std::string> key_lines(const ConsoleInfo& info, int w) {
  const std::vector<std::string> items = {"enter capture",
                                          "up/down select",
                                          "pgup/pgdn move it",
                                          "del delete",
                                          "tab times",
                                          view::cat({chord_or(info, "motion.start"), " play x0.5"}),
                                          view::cat({chord_or(info, "gait.save"), " save"}),
                                          view::cat({chord_or(info, "ui.teach"), "/esc leave"})};
  std::vector<std::string> lines(1);
  for (const std::string& item : items) {
    std::string& line = lines.back();
    if (!line.empty() && text_width(line) + 2 + text_width(item) > w) {
      lines.push_back(item);
    } else {
      line += view::cat({line.empty() ? "" : "  ", item});
    }
  }
  return lines;
}

constexpr int kFixedRows = 3;  ///< what the robot does, what a capture takes, the list's header

}  // namespace

std::optional<std::vector<double>> present_pose(const RobotModel& robot,
                                                const LoopSnapshot& snapshot, std::string& why,
                                                std::string* note) {
  if (snapshot.state == MotionState::Running || snapshot.state == MotionState::Stopping ||
      snapshot.blending) {
    why = "the robot is moving: capture once it holds still";
    return std::nullopt;
  }
  const std::size_t n = robot.module_count();
  if (snapshot.desired_deg.size() < n || snapshot.feedback.size() < n) {
    why = "no reading of the robot yet";
    return std::nullopt;
  }
  std::vector<double> pose(n, 0.0);
  std::string clamped;
  for (std::size_t m = 0; m < n; ++m) {
    const ModuleSpec& spec = robot.modules[m];
    const bool held = snapshot.torque_on &&
                      (m >= snapshot.torque_expected.size() || snapshot.torque_expected[m] != 0);
    double a = snapshot.desired_deg[m];
    const std::string who = view::cat({"module ", view::integer(m), " (id ",
                                       view::integer(static_cast<long long>(spec.servo_id)), ")"});
    if (!held) {
      const ServoFeedback& f = snapshot.feedback[m];
      if (!f.ever_read || f.stale || f.implausible) {
        why = view::cat({who, f.implausible ? " reads an impossible position" : " is not read",
                         ": cannot capture"});
        return std::nullopt;
      }
      a = f.position_deg;
    }
    if (!std::isfinite(a)) {
      why = view::cat({who, " has no finite angle: cannot capture"});
      return std::nullopt;
    }
    const double limited = std::clamp(a, spec.min_deg, spec.max_deg);
    if (limited != a) {
      clamped += view::cat({clamped.empty() ? "" : ", ", view::integer(m)});
    }
    pose[m] = limited;
  }
  if (note != nullptr) {
    note->clear();
    if (!clamped.empty()) *note = view::cat({"clamped to the joint limits: module ", clamped});
  }
  return pose;
}

int view::teach_rows(const ConsoleInfo& info, const UiState& ui, int w, int h, int table_rows) {
  const int keys = static_cast<int>(key_lines(info, w - 3).size());
  const int list = std::max(1, static_cast<int>(ui.teach.keyframes.size()));
  const int want = 2 + kFixedRows + list + keys;
  return std::clamp(h - table_rows, std::min(h, 2 + kFixedRows + 1 + keys), want);
}

void draw_teach(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                const LoopSnapshot& snapshot, const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  const TeachScreen& t = ui.teach;
  const std::size_t n = t.keyframes.size();
  std::string title =
      view::cat({"teach-in: ", view::integer(n), n == 1 ? " keyframe" : " keyframes"});
  if (!t.saved_as.empty()) title += view::cat({g.separator, "saved as ", t.saved_as});
  area.box(title, info.ascii, Role::Title);
  view::Area inner(canvas, x + 1, y + 1, w - 2, h - 2);
  const int iw = inner.width(), ih = inner.height();
  if (iw <= 2 || ih <= 0) return;
  const int room = iw - 1;
  int row = 0;

  const auto [doing, role] = robot_line(info, snapshot);
  inner.put(1, row++, view::truncate(doing, room, g.ellipsis), role);

  // What enter would capture now, the selected joint first.
  if (row < ih) {
    std::string why;
    const auto pose = info.robot != nullptr ? present_pose(*info.robot, snapshot, why)
                                            : std::optional<std::vector<double>>{};
    if (!pose) {
      inner.put(1, row, view::truncate(view::cat({"now: ", why}), room, g.ellipsis), Role::Warn);
    } else {
      const std::size_t m = std::min(ui.servo_cursor, pose->size() - 1);
      const std::string joint = view::cat(
          {"now: module ", view::integer(m), " ", view::fixed((*pose)[m], 1), g.degree, "  pose "});
      const int used = inner.put(1, row, joint, Role::Title, room);
      inner.put(1 + used, row, angles_text(*pose, room - used, g.ellipsis), Role::Normal);
    }
    ++row;
  }

  // The keys take the bottom rows.
  const std::vector<std::string> keys = key_lines(info, room);
  const int key_rows = std::min(static_cast<int>(keys.size()), std::max(0, ih - row - 2));
  for (int k = 0; k < key_rows; ++k) {
    inner.put(1, ih - key_rows + k, keys[static_cast<std::size_t>(k)], Role::Dim);
  }

  // The keyframes: a header, then as many rows as fit, the cursor in view.
  const int list_top = row;
  const int list_rows = ih - key_rows - list_top - 1;
  if (list_rows <= 0) return;
  constexpr int kName = 12, kTime = 7;
  const int angles_col = 2 + 3 + 1 + kName + 1 + kTime + 1 + kTime + 2;
  std::string header = view::cat({"  ", view::pad_left("#", 3), " ", view::pad_right("name", kName),
                                  " ", view::pad_left("move s", kTime), " ",
                                  view::pad_left("hold s", kTime), "  angles, head first (deg)"});
  inner.put(0, list_top, view::truncate(header, iw, g.ellipsis), Role::Title);
  if (n == 0) {
    inner.put(2, list_top + 1,
              view::truncate("nothing yet: enter captures the present pose", room - 1, g.ellipsis),
              Role::Dim);
    return;
  }
  const auto rows = static_cast<std::size_t>(list_rows);
  const std::size_t cursor = std::min(t.cursor, n - 1);
  std::size_t first = 0;
  if (n > rows) first = std::min(cursor > rows / 2 ? cursor - rows / 2 : 0, n - rows);
  for (std::size_t r = 0; r < rows && first + r < n; ++r) {
    const std::size_t i = first + r;
    const TeachKeyframe& k = t.keyframes[i];
    const int yy = list_top + 1 + static_cast<int>(r);
    const bool here = i == cursor;
    const Role base = here ? Role::Highlight : Role::Normal;
    if (here) {
      inner.fill(0, yy, iw, 1, U' ', Role::Highlight);
      inner.put(0, yy, g.cursor, Role::Highlight);
    }
    // The first keyframe is where the sequence starts: its move time is not used.
    const std::string move = i == 0 ? std::string("start") : seconds(k.move_s);
    const std::string line = view::cat(
        {view::pad_left(view::integer(i + 1), 3), " ",
         view::pad_right(view::truncate(k.name, kName, g.ellipsis), kName), " ",
         view::pad_left(move, kTime), " ", view::pad_left(seconds(k.hold_s), kTime), "  "});
    inner.put(2, yy, line, base);
    if (angles_col < iw) {
      inner.put(angles_col, yy, angles_text(k.angles_deg, iw - angles_col - 1, g.ellipsis),
                here ? base : Role::Dim);
    }
  }
  if (first > 0) area.put(w - 1, 1 + list_top + 1, g.up, Role::Dim);
  if (first + rows < n) area.put(w - 1, list_top + static_cast<int>(rows), g.down, Role::Dim);
}

}  // namespace snake
