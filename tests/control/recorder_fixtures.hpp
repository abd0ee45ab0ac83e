// What the recorder tests share: a temporary folder, a recorder configuration and records.
#pragma once

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "../temp_dir.hpp"
#include "snake/control/recorder.hpp"
#include "snake/control/tick_record.hpp"

namespace snake::test {

namespace fs = std::filesystem;

inline RecorderConfig config_for(std::string path, std::size_t modules) {
  RecorderConfig c;
  c.path = std::move(path);
  c.modules = modules;
  c.gait_names = {"lateral_undulation"};
  c.param_names = {{"lateral.amplitude_deg", "vertical.offset_deg", "head.lateral.phase_deg"}};
  return c;
}

inline std::unique_ptr<Recorder> open_or_fail(RecorderConfig config) {
  std::string error;
  std::unique_ptr<Recorder> r = Recorder::open(std::move(config), error);
  INFO(error);
  REQUIRE(r != nullptr);
  return r;
}

inline TickRecord tick_record(std::size_t modules, std::uint64_t tick, std::size_t params = 3) {
  TickRecord r;
  r.resize(modules, params);
  r.tick = tick;
  r.t_s = static_cast<double>(tick) * 0.01;
  r.state = MotionState::Running;
  r.param_count = 3;
  r.params[0] = 30.0;
  r.params[1] = -5.0;
  r.params[2] = 45.0;
  return r;
}

inline ControlEvent event_at(std::uint64_t tick, EventKind kind, std::string_view text) {
  ControlEvent e;
  e.tick = tick;
  e.t_s = static_cast<double>(tick) * 0.01;
  e.kind = kind;
  e.set_text(text);
  return e;
}

}  // namespace snake::test
