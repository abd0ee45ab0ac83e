// What a replay costs: reading a recording (the recorder's own CSV of a 16-module run), its
// memory, and the rebuild after a jump (history and log up to the new row) against the UI's
// 33 ms frame. Prints MB/s, rows/s, bytes per row, and the rebuild in ms and as a share of a
// frame (best of 5 runs).
//
// Usage: replay_bench [SECONDS_OF_RECORDING]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "../temp_dir.hpp"
#include "snake/control/recorder.hpp"
#include "snake/replay/recording.hpp"
#include "snake/tui/replay_session.hpp"

using namespace snake;

namespace {

/// Bytes a row holds: the record and its vectors' storage, plus glibc's 16 bytes per block
/// (counted, not measured: the process's RSS keeps what the file's text used).
std::size_t row_bytes(const TickRecord& r) {
  std::size_t bytes = sizeof(TickRecord);
  std::size_t blocks = 0;
  auto add = [&](const auto& v) {
    bytes += v.capacity() * sizeof(v[0]);
    blocks += v.capacity() > 0 ? 1 : 0;
  };
  add(r.params);
  add(r.desired_deg);
  add(r.goal_deg);
  add(r.present_deg);
  add(r.current_ma);
  add(r.voltage_v);
  add(r.temperature_c);
  add(r.error_bits);
  add(r.stale);
  add(r.clamp_bits);
  add(r.contact);
  return bytes + 16 * blocks;
}

/// A run as the dry run records it: 16 modules, sidewinding's 34 parameter columns, the world.
void write_recording(const std::string& path, std::size_t ticks) {
  RecorderConfig rc;
  rc.path = path;
  rc.modules = 16;
  rc.world = true;
  rc.start_writer = false;
  rc.capacity_ticks = ticks + 1;
  rc.gait_names = {"sidewinding"};
  rc.source_kinds = {"gait"};
  rc.param_names.emplace_back();
  for (int p = 0; p < 34; ++p) {
    // Appended, not "p" + ...: that trips a false -Wrestrict in g++ 12.
    std::string name("p");
    name.append(std::to_string(p)).append(".value");
    rc.param_names[0].push_back(std::move(name));
  }
  std::string error;
  auto recorder = Recorder::open(rc, error);
  if (!recorder) {
    std::fprintf(stderr, "%s\n", error.c_str());
    std::exit(1);
  }
  TickRecord r;
  r.resize(16, 34);
  r.param_count = 34;
  for (std::size_t i = 0; i < ticks; ++i) {
    const double t = 0.01 * static_cast<double>(i);
    r.t_s = t;
    r.tick = i;
    r.state = MotionState::Running;
    for (std::size_t p = 0; p < 34; ++p) r.params[p] = 10.0 + static_cast<double>(p);
    for (std::size_t m = 0; m < 16; ++m) {
      const double a = 30.0 * std::sin(6.28 * 0.5 * t + 0.8 * static_cast<double>(m));
      r.desired_deg[m] = a;
      r.goal_deg[m] = a;
      r.present_deg[m] = a - 0.7;
      r.current_ma[m] = 2.69 * std::round(50.0 * std::cos(t + static_cast<double>(m)));
      r.voltage_v[m] = 12.0;
      r.temperature_c[m] = 30.0 + 0.001 * t;
    }
    r.x_m = 0.01 * t;
    r.y_m = 0.0;
    r.heading_deg = 1.0;
    if (i % 1000 == 0) {
      ControlEvent e;
      e.t_s = t;
      e.tick = i;
      e.kind = EventKind::Mark;
      e.set_text("mark");
      recorder->record_event(e);
    }
    recorder->record(r);
  }
  recorder->close();
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 600.0;
  const auto ticks = static_cast<std::size_t>(std::max(1.0, seconds * 100.0));
  test::TempDir dir("snake-replay-bench");
  const std::string path = dir.file("run.csv");
  write_recording(path, ticks);
  const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;

  double best_read = 1e300;
  std::size_t bytes_per_row = 0;
  for (int run = 0; run < 5; ++run) {
    const auto start = std::chrono::steady_clock::now();
    std::string error;
    const std::optional<Recording> rec = read_recording(path, error);
    const auto end = std::chrono::steady_clock::now();
    if (!rec) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
    best_read = std::min(best_read, std::chrono::duration<double>(end - start).count());
    bytes_per_row = row_bytes(rec->rows.front());
  }

  std::string error;
  const std::optional<Recording> rec = read_recording(path, error);
  ReplaySession session(*rec);
  ServoHistory history(16);
  LogBook log;
  double best_jump = 1e300;
  for (int run = 0; run < 5; ++run) {
    Command seek;
    seek.action = ActionId::ReplaySeek;
    seek.value = run % 2 == 0 ? rec->end_s() * 0.9 : rec->end_s() * 0.5;
    session.command(seek);
    const auto start = std::chrono::steady_clock::now();
    session.update(0.0, history, log);
    const auto end = std::chrono::steady_clock::now();
    best_jump = std::min(best_jump, std::chrono::duration<double>(end - start).count());
  }
  std::printf("recording: %.0f s at 100 Hz, 16 modules, %zu rows, %.1f MB\n", seconds, ticks, mb);
  std::printf("read: %.2f s (%.0f MB/s, %.0f rows/s), %zu bytes of memory per row (%.0f MB)\n",
              best_read, mb / best_read, static_cast<double>(ticks) / best_read, bytes_per_row,
              static_cast<double>(bytes_per_row) * static_cast<double>(ticks) / 1e6);
  std::printf("jump (rebuild 60 s of history and the log): %.2f ms = %.2f of a 33 ms frame\n",
              best_jump * 1e3, best_jump / 0.033);
  return 0;
}
