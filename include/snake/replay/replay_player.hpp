// Where a replay is in its recording and how it moves: play/pause, speed, step, seek, jump to
// events. Pure and clock-free: the console passes the wall time that went by.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "snake/replay/recording.hpp"

namespace snake {

class ReplayPlayer {
 public:
  static constexpr double kMinSpeed = 0.1;
  static constexpr double kMaxSpeed = 10.0;
  /// replay.rewind / replay.skip move this far.
  static constexpr double kSkipS = 5.0;

  /// Paused at the first row. `recording` must outlive the player.
  explicit ReplayPlayer(const Recording& recording);

  /// While playing, moves `wall_dt_s` times the speed forward through the recording's time;
  /// pauses at the end. Non-finite or negative `wall_dt_s` moves nothing.
  void advance(double wall_dt_s);
  void play();
  void pause();
  void toggle();
  bool playing() const { return playing_; }

  /// The speeds 0.1, 0.25, 0.5, 1, 2, 4, 10 in turn.
  void slower();
  void faster();
  /// Clamped to [kMinSpeed, kMaxSpeed]; non-finite is refused (false).
  bool set_speed(double speed);
  double speed() const { return speed_; }

  /// Pauses and moves `rows` rows (negative: back), clamped to the recording.
  void step(long rows);
  /// Goes to recording time `t_s` (clamped to the recording); false for a non-finite time.
  bool seek(double t_s);
  /// To the row of the next (previous) event after (before) the current row; false when none.
  bool next_event();
  bool prev_event();

  std::size_t row() const { return row_; }
  /// Recording time: the row's time while paused, between rows while playing.
  double t_s() const { return t_s_; }
  /// Bumped by every move that is not playing forward (seek, step, jump, rewind): the console
  /// then rebuilds what it accumulates from snapshots (histories, the log) up to row().
  std::uint64_t jumps() const { return jumps_; }

 private:
  const Recording& recording_;
  std::size_t row_ = 0;
  double t_s_ = 0.0;
  double speed_ = 1.0;
  bool playing_ = false;
  std::uint64_t jumps_ = 0;
};

/// Reads a time typed for replay.seek: seconds ("12.5"), minutes and seconds ("1:05.5"), or an
/// offset from `now_s` ("+5", "-2.5"). Nothing for anything else (or a non-finite value).
std::optional<double> parse_seek_time(std::string_view text, double now_s);

}  // namespace snake
