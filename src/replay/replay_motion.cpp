// A recorded run's goals as a motion source: checked against the robot once, then interpolated.
#include "snake/replay/replay_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "snake/control/actions.hpp"

namespace snake {
namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

std::string format(const char* fmt, ...) {
  std::va_list args;
  va_start(args, fmt);
  char buffer[512];
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

bool moving(MotionState s) {
  return s == MotionState::Running || s == MotionState::Stopping;
}

bool torque_on(MotionState s) {
  return s == MotionState::Armed || moving(s);
}

/// "replay:" and the file's name, cut to what a gait.select command can carry, so that a
/// script or the picker can always select it.
std::string source_name(const std::string& path) {
  std::string name = "replay:" + std::filesystem::path(path).filename().string();
  if (name.size() > Command::kTextCapacity - 1) name.resize(Command::kTextCapacity - 1);
  return name;
}

}  // namespace

std::unique_ptr<RecordingMotion> make_recording_motion(const Recording& recording,
                                                       const RobotModel& robot,
                                                       std::string& error) {
  const std::string& file = recording.path;
  const std::size_t n = robot.module_count();
  if (recording.modules != n) {
    error = format("%s: the recording has %zu modules, robot '%s' has %zu: not played on it",
                   file.c_str(), recording.modules, robot.name.c_str(), n);
    return nullptr;
  }
  // The first run: from the first row that moved to its last moving row before the robot
  // stopped holding (a fault, the stop key, a disarm); holds while armed in between are kept.
  const std::vector<TickRecord>& rows = recording.rows;
  std::size_t first = 0;
  while (first < rows.size() && !moving(rows[first].state)) ++first;
  if (first == rows.size()) {
    error = format("%s: the recording never ran (no running or stopping row): nothing to play",
                   file.c_str());
    return nullptr;
  }
  std::size_t end = first;  // one past the segment of rows with torque on
  while (end < rows.size() && torque_on(rows[end].state)) ++end;
  std::size_t last = end - 1;
  while (!moving(rows[last].state)) --last;
  const std::size_t count = last - first + 1;
  if (count < 2) {
    error = format("%s: the recording moved for one row only (row %zu): nothing to play",
                   file.c_str(), first);
    return nullptr;
  }

  auto motion = std::unique_ptr<RecordingMotion>(new RecordingMotion());
  motion->name_ = source_name(file);
  motion->modules_ = n;
  motion->first_row_ = first;
  motion->first_t_s_ = rows[first].t_s;
  motion->times_s_.resize(count);
  motion->goals_.assign(count * n, std::numeric_limits<double>::quiet_NaN());

  for (std::size_t r = 0; r < count; ++r) {
    const TickRecord& row = rows[first + r];
    const double t = row.t_s - rows[first].t_s;
    if (!std::isfinite(t) || (r > 0 && !(t > motion->times_s_[r - 1]))) {
      error = format("%s: row %zu (t = %.3f s): the time does not increase: not played",
                     file.c_str(), first + r, row.t_s);
      return nullptr;
    }
    motion->times_s_[r] = t;
    for (std::size_t m = 0; m < n && m < row.goal_deg.size(); ++m) {
      motion->goals_[r * n + m] = row.goal_deg[m];
    }
  }
  for (std::size_t m = 0; m < n; ++m) {
    // A missing goal holds the one before it; missing ones at the start take the first found.
    double held = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t r = 0; r < count && !std::isfinite(held); ++r) {
      if (std::isfinite(motion->goals_[r * n + m])) held = motion->goals_[r * n + m];
    }
    const ModuleSpec& spec = robot.modules[m];
    if (!std::isfinite(held)) {
      error = format(
          "%s: module %zu (servo id %d) has no finite goal in the rows played "
          "(rows %zu to %zu): not played",
          file.c_str(), m, spec.servo_id, first, last);
      return nullptr;
    }
    for (std::size_t r = 0; r < count; ++r) {
      double& g = motion->goals_[r * n + m];
      if (std::isfinite(g)) {
        held = g;
      } else {
        g = held;
      }
      if (g < spec.min_deg || g > spec.max_deg) {
        // Checked at the edge: a recording from another robot or an edited file is refused
        // whole, never clamped into something nobody recorded.
        error = format(
            "%s: row %zu (t = %.3f s): module %zu (servo id %d) goal %.3f deg is "
            "outside its joint limits [%g, %g] on robot '%s': not played",
            file.c_str(), first + r, rows[first + r].t_s, m, spec.servo_id, g, spec.min_deg,
            spec.max_deg, robot.name.c_str());
        return nullptr;
      }
    }
  }

  double peak = 0.0;
  for (std::size_t r = 1; r < count; ++r) {
    const double dt = motion->times_s_[r] - motion->times_s_[r - 1];
    for (std::size_t m = 0; m < n; ++m) {
      peak = std::max(peak,
                      std::fabs(motion->goals_[r * n + m] - motion->goals_[(r - 1) * n + m]) / dt);
    }
  }
  motion->peak_deg_s_ = peak;
  // The blend starts wherever the robot holds; the straight pose stands in for it. A smoothstep
  // over T moves at most 1.5 d / T: at half the joint speed limit that is 3 d / v.
  double farthest = 0.0;
  for (std::size_t m = 0; m < n; ++m) farthest = std::max(farthest, std::fabs(motion->goals_[m]));
  const double v = robot.max_joint_speed_deg_s;
  const double blend = v > 0.0 ? 3.0 * farthest / v : 0.0;
  motion->transition_s_ = std::max(RecordingMotion::kMinTransitionS, blend);

  const std::string filename = std::filesystem::path(file).filename().string();
  motion->description_ =
      format("the recorded run %s, rows %zu to %zu (t = %.2f to %.2f s, %.2f s)%s",
             filename.c_str(), first, last, rows[first].t_s, rows[last].t_s, motion->duration_s(),
             end < rows.size() ? format("; the rest after the %s at t = %.2f s is not played",
                                        motion_state_name(rows[end].state), rows[end].t_s)
                                     .c_str()
                               : "");
  motion->restart();
  error.clear();
  return motion;
}

void RecordingMotion::restart() {
  time_s_ = 0.0;
  cursor_ = 0;
}

void RecordingMotion::write(std::size_t r, double t_s, std::span<double> out_deg) const {
  const std::size_t n = std::min(modules_, out_deg.size());
  const double* g0 = goals_.data() + r * modules_;
  if (r + 1 >= times_s_.size()) {
    std::copy_n(g0, n, out_deg.begin());
    return;
  }
  const double* g1 = g0 + modules_;
  const double a = std::clamp((t_s - times_s_[r]) / (times_s_[r + 1] - times_s_[r]), 0.0, 1.0);
  for (std::size_t m = 0; m < n; ++m) out_deg[m] = g0[m] + (g1[m] - g0[m]) * a;
}

void RecordingMotion::sample(double t_s, std::span<double> out_deg) const {
  if (times_s_.empty()) return;
  const double t = std::clamp(std::isfinite(t_s) ? t_s : 0.0, 0.0, duration_s());
  // The last row at or before t (the first row after it, minus one).
  const auto after = std::upper_bound(times_s_.begin(), times_s_.end(), t);
  const std::size_t r =
      after == times_s_.begin() ? 0 : static_cast<std::size_t>(after - times_s_.begin()) - 1;
  write(r, t, out_deg);
}

void RecordingMotion::step(const MotionStep& step, std::span<double> out_deg) {
  if (times_s_.empty()) return;
  // At most as fast as recorded, either way: the recorded goals already moved the joints as
  // fast as that run did, and gait.faster must not make them exceed it.
  double dt = std::isfinite(step.source_dt_s) ? step.source_dt_s : 0.0;
  const double wall = std::isfinite(step.wall_dt_s) ? std::max(0.0, step.wall_dt_s) : 0.0;
  dt = std::clamp(dt, -wall, wall);
  if (step.blending_in) dt = 0.0;  // the loop brings the body to where the replay is first
  time_s_ = std::clamp(time_s_ + dt, 0.0, duration_s());
  // The cursor walks on from the last tick's row: a tick moves it a row or two, no search.
  while (cursor_ + 1 < times_s_.size() && times_s_[cursor_ + 1] <= time_s_) ++cursor_;
  while (cursor_ > 0 && times_s_[cursor_] > time_s_) --cursor_;
  write(cursor_, time_s_, out_deg);
}

double RecordingMotion::phase_deg() const {
  const double d = duration_s();
  if (!(d > 0.0)) return 0.0;
  return std::clamp(time_s_ / d, 0.0, 1.0) * 359.999;
}

}  // namespace snake
