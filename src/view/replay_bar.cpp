// The replay's time bar: where the replay is in its recording, how fast it plays, and the
// recording's events along it (faults and marks stand out), so the operator sees where to jump.
#include <algorithm>
#include <cmath>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

/// "1:05.3" past a minute, "12.3" below (seconds).
std::string clock_text(double t_s) {
  if (!std::isfinite(t_s)) return "--";
  const double t = std::max(0.0, t_s);
  if (t < 60.0) return view::fixed(t, 1);
  const auto minutes = static_cast<long long>(t / 60.0);
  const double rest = t - 60.0 * static_cast<double>(minutes);
  // Built with cat: inserting the leading zero trips a false -Wrestrict in g++ 12.
  return view::cat({view::integer(minutes), rest < 10.0 ? ":0" : ":", view::fixed(rest, 1)});
}

std::string speed_text(double speed) {
  return view::cat(
      {speed < 1.0 ? view::fixed(speed, speed < 0.25 ? 1 : 2) : view::fixed(speed, 0), "x"});
}

/// How much an event kind matters on the bar: a fault hides a mark hides the rest in one cell.
int rank(EventKind kind) {
  switch (kind) {
    case EventKind::Fault:
      return 3;
    case EventKind::Mark:
      return 2;
    case EventKind::Warning:
      return 1;
    default:
      return 0;
  }
}

}  // namespace

void draw_replay_bar(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                     const UiState& ui) {
  const ReplayBar& bar = ui.replay;
  if (!bar.active || w <= 0) return;
  view::Area area(canvas, x, y, w, 1);
  const bool ascii = info.ascii;
  const std::string state =
      bar.playing ? (ascii ? "> PLAY" : "\u25B6 PLAY") : (ascii ? "|| PAUSE" : "\u23F8 PAUSE");
  const std::string head =
      view::cat({" ", state, " ", speed_text(bar.speed), "  ", clock_text(bar.t_s - bar.start_s),
                 " / ", clock_text(bar.end_s - bar.start_s), "  tick ",
                 view::integer(static_cast<long long>(bar.tick)), " "});
  int col = area.put(0, 0, head, bar.playing ? Role::Ok : Role::Warn);
  const int left = w - col - 1;
  if (left < 10) return;
  const double span = bar.end_s - bar.start_s;
  auto column = [&](double t) {
    if (!(span > 0.0)) return 0;
    const double f = std::clamp((t - bar.start_s) / span, 0.0, 1.0);
    return static_cast<int>(std::lround(f * (left - 1)));
  };
  const int at = column(bar.t_s);
  const char32_t played = ascii ? U'=' : U'\u2501';
  const char32_t ahead = ascii ? U'-' : U'\u2500';
  std::vector<int> marks(static_cast<std::size_t>(left), -1);
  for (const auto& [t, kind] : bar.events) {
    int& m = marks[static_cast<std::size_t>(column(t))];
    m = std::max(m, rank(kind));
  }
  for (int i = 0; i < left; ++i) {
    const int m = marks[static_cast<std::size_t>(i)];
    char32_t ch = i < at ? played : ahead;
    Role role = i < at ? Role::Title : Role::Dim;
    if (m == 3) {
      ch = U'!';
      role = Role::Fault;
    } else if (m == 2) {
      ch = U'|';
      role = Role::Warn;
    } else if (m >= 0) {
      ch = ascii ? U'.' : U'\u00B7';
      role = m == 1 ? Role::Warn : Role::Normal;
    }
    if (i == at) {
      ch = ascii ? U'O' : U'\u25CF';
      role = Role::Highlight;
    }
    area.put_char(col + i, 0, ch, role);
  }
}

}  // namespace snake
