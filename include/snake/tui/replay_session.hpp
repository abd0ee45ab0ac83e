// A replay as the console sees it: the recording, where the replay is, the snapshot shown, and
// what the console accumulates from snapshots (servo history, log) kept as it would have been.
#pragma once

#include <cstdint>

#include "snake/control/actions.hpp"
#include "snake/control/loop_snapshot.hpp"
#include "snake/replay/recording.hpp"
#include "snake/replay/replay_player.hpp"
#include "snake/view/console_view.hpp"
#include "snake/view/log_book.hpp"

namespace snake {

/// Drives the console from a recording instead of the control loop: nothing is sent to any
/// servo. UI thread only; no curses (the terminal loop is run_replay_console()).
class ReplaySession {
 public:
  /// The console's history gets one sample per this much recording time at most, as a live
  /// console samples its ~30 Hz frames.
  static constexpr double kHistorySpacingS = 1.0 / 30.0;
  /// After a jump the history is rebuilt from this far back (the longest strip chart).
  static constexpr double kHistoryRebuildS = 60.0;

  /// Paused at the first row, with the log and history as they were there. `recording` must
  /// outlive the session.
  explicit ReplaySession(const Recording& recording);

  /// A replay.* command (from the key handler) or app.quit; anything else is ignored (the key
  /// handler refuses motion commands in a replay before they get here).
  void command(const Command& command);
  /// The stop key: a replay pauses.
  void stop() { player_.pause(); }

  /// Moves the replay on by `wall_dt_s` (while playing) and brings `history` and `log` up to the
  /// new row: forward, the rows and events passed; after a jump, rebuilt. True when the row
  /// changed (or on the first call).
  bool update(double wall_dt_s, ServoHistory& history, LogBook& log);

  const LoopSnapshot& snapshot() const { return snapshot_; }
  const ReplayPlayer& player() const { return player_; }
  /// The time bar's contents.
  void describe(ReplayBar& bar) const;
  bool quit_requested() const { return quit_; }

 private:
  void rebuild(ServoHistory& history, LogBook& log);
  void feed_history(std::size_t row, ServoHistory& history);

  const Recording& recording_;
  ReplayPlayer player_;
  LoopSnapshot snapshot_;
  LoopSnapshot scratch_;  ///< for history samples of rows not shown
  std::size_t shown_row_ = 0;
  std::uint64_t seen_jumps_ = 0;
  std::size_t next_event_ = 0;  ///< the first recording event not yet in the log
  double last_sample_t_ = -1.0e300;
  bool first_ = true;
  bool quit_ = false;
};

/// The console's motion sources for a recording, indexed like its rows' TickRecord::gait: each
/// source's name and kind, and its parameters in the recording's order (source_params). A gait
/// or sequence of that name in `gaits` / `sequences` gives its description, file and ranges.
std::vector<SourceInfo> replay_sources(const Recording& recording,
                                       const std::vector<GaitSpec>& gaits,
                                       const std::vector<SequenceSpec>& sequences);

}  // namespace snake
