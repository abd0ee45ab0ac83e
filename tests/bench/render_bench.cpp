// Cost of rendering the whole console screen (the pure views) at 80x24 and 200x50: what the UI
// thread pays per frame before curses. Prints microseconds per frame (best of 5 runs).
//
// Usage: render_bench [FRAMES]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "../view/view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 300;
  ViewRig rig(16);
  LoopSnapshot snapshot = sidewinding_snapshot(rig);
  make_running(snapshot);
  const ServoHistory history = filled_history(snapshot);
  const LogBook log = log_of(snapshot);
  UiState ui;
  std::size_t cells = 0;
  std::printf("%-8s %14s\n", "size", "us/frame");
  for (const auto& [w, h] : {std::pair{80, 24}, std::pair{200, 50}}) {
    double best = 1e300;
    for (int run = 0; run < 5; ++run) {
      const auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < frames; ++i) {
        snapshot.t_s += 0.033;
        const TextCanvas canvas = render_console(rig.info, snapshot, history, log, ui, w, h);
        cells += static_cast<std::size_t>(canvas.at(0, 0).ch);
      }
      const auto end = std::chrono::steady_clock::now();
      best =
          std::min(best, std::chrono::duration<double, std::micro>(end - start).count() / frames);
    }
    std::printf("%3dx%-4d %14.1f\n", w, h, best);
  }
  std::fprintf(stderr, "(checksum %zu)\n", cells);
  return 0;
}
