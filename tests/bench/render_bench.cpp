// Cost of rendering the whole console screen (the pure views) at 80x24 and 200x50: what the UI
// thread pays per frame before curses, without and with the strip charts (ui.plot) over a full
// minute of history; and what ServoHistory::add costs per snapshot. Prints microseconds (best of
// 5 runs).
//
// Usage: render_bench [FRAMES]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "../view/view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

/// The running sidewinder over the minute before `end`, one snapshot per plot spacing: every
/// ring of the strip charts full.
ServoHistory minute_history(const ViewRig& rig, const LoopSnapshot& end, double& add_us) {
  ServoHistory h(rig.robot.module_count());
  const int n = static_cast<int>(ServoHistory::kPlotSpanS / ServoHistory::kPlotSpacingS) + 8;
  std::vector<LoopSnapshot> snapshots;
  snapshots.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double ago = (n - 1 - k) * ServoHistory::kPlotSpacingS;
    LoopSnapshot s = sidewinding_snapshot(rig, end.gait_time_s - ago);
    make_running(s);
    s.t_s = end.t_s - ago;
    s.late_s = 0.0003 + 0.0002 * std::sin(s.t_s);
    snapshots.push_back(s);
  }
  h.add(snapshots.front());  // the first add sizes the rings
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 1; k < snapshots.size(); ++k) h.add(snapshots[k]);
  const auto stop = std::chrono::steady_clock::now();
  add_us = std::chrono::duration<double, std::micro>(stop - start).count() /
           static_cast<double>(snapshots.size() - 1);
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  ViewRig rig(16);
  LoopSnapshot snapshot = sidewinding_snapshot(rig);
  make_running(snapshot);
  const ServoHistory history = filled_history(snapshot);
  const LogBook log = log_of(snapshot);
  double add_us = 0.0;
  const ServoHistory minute = minute_history(rig, snapshot, add_us);
  std::size_t cells = 0;

  struct Case {
    const char* name;
    bool plot;
    double span_s;
  };
  std::printf("%-8s %-12s %14s\n", "size", "screen", "us/frame");
  for (const Case& c : {Case{"console", false, 10.0}, Case{"plot 10 s", true, 10.0},
                        Case{"plot 60 s", true, 60.0}}) {
    UiState ui;
    ui.plot.shown = c.plot;
    ui.plot.span_s = c.span_s;
    const ServoHistory& h = c.plot ? minute : history;
    for (const auto& [w, ht] : {std::pair{80, 24}, std::pair{200, 50}}) {
      double best = 1e300;
      for (int run = 0; run < 5; ++run) {
        LoopSnapshot s = snapshot;
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < frames; ++i) {
          // The plain screen's clock moves on; the plot's stays at the end of its history, so
          // every frame draws the full window.
          if (!c.plot) s.t_s += 0.033;
          const TextCanvas canvas = render_console(rig.info, s, h, log, ui, w, ht);
          cells += static_cast<std::size_t>(canvas.at(0, 0).ch);
        }
        const auto end = std::chrono::steady_clock::now();
        best =
            std::min(best, std::chrono::duration<double, std::micro>(end - start).count() / frames);
      }
      std::printf("%3dx%-4d %-12s %14.1f\n", w, ht, c.name, best);
    }
  }
  std::printf("ServoHistory::add (16 modules, plot rings full) %.2f us/snapshot\n", add_us);
  std::fprintf(stderr, "(checksum %zu)\n", cells);
  return 0;
}
