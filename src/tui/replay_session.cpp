// The replay's state for the console: the player moved by replay.* commands, the snapshot of its
// row, and the history and log the console would have accumulated up to there.
#include "snake/tui/replay_session.hpp"

#include <algorithm>
#include <filesystem>

namespace snake {

ReplaySession::ReplaySession(const Recording& recording)
    : recording_(recording), player_(recording) {
  replay_snapshot(recording_, 0, snapshot_);
}

void ReplaySession::command(const Command& c) {
  switch (c.action) {
    case ActionId::ReplayPlayPause:
      player_.toggle();
      break;
    case ActionId::ReplayStepBack:
      player_.step(-1);
      break;
    case ActionId::ReplayStepForward:
      player_.step(+1);
      break;
    case ActionId::ReplaySlower:
      player_.slower();
      break;
    case ActionId::ReplayFaster:
      player_.faster();
      break;
    case ActionId::ReplayRewind:
      player_.seek(player_.t_s() - ReplayPlayer::kSkipS);
      break;
    case ActionId::ReplaySkip:
      player_.seek(player_.t_s() + ReplayPlayer::kSkipS);
      break;
    case ActionId::ReplayPrevEvent:
      player_.prev_event();
      break;
    case ActionId::ReplayNextEvent:
      player_.next_event();
      break;
    case ActionId::ReplaySeek:
      player_.seek(c.value);  // non-finite is refused by the player
      break;
    case ActionId::AppQuit:
      quit_ = true;
      break;
    default:
      break;
  }
}

void ReplaySession::feed_history(std::size_t row, ServoHistory& history) {
  const double t = recording_.rows[row].t_s;
  if (t - last_sample_t_ < kHistorySpacingS) return;
  last_sample_t_ = t;
  replay_snapshot(recording_, row, scratch_);
  history.add(scratch_);
}

void ReplaySession::rebuild(ServoHistory& history, LogBook& log) {
  const std::size_t row = player_.row();
  history.clear();
  last_sample_t_ = -1.0e300;
  const std::size_t from = recording_.row_at(recording_.rows[row].t_s - kHistoryRebuildS);
  for (std::size_t r = from; r <= row; ++r) feed_history(r, history);
  log = LogBook{};
  next_event_ = 0;
  // What is replayed, first in the log: the file, its run, and how it was read.
  auto intro = [&](const std::string& text) {
    ControlEvent e;
    e.t_s = recording_.start_s();
    e.tick = recording_.rows.front().tick;
    e.kind = EventKind::Info;
    e.set_text(text);
    log.add(e);
  };
  // The file's name: the screen (and its goldens) the same wherever the recording lies.
  std::string what = "replaying " + std::filesystem::path(recording_.path).filename().string() +
                     ": " + std::to_string(recording_.rows.size()) + " ticks";
  if (!recording_.robot_name.empty()) what += ", robot " + recording_.robot_name;
  if (!recording_.started_utc.empty()) what += ", recorded " + recording_.started_utc;
  if (!recording_.version.empty()) what += " by version " + recording_.version;
  intro(what + "; nothing is sent to any servo");
  if (!recording_.flight_reason.empty()) {
    intro("flight record of the fault: " + recording_.flight_reason);
  }
  for (const std::string& note : recording_.notes) intro("read: " + note);
}

bool ReplaySession::update(double wall_dt_s, ServoHistory& history, LogBook& log) {
  if (recording_.empty()) return false;
  const std::size_t before = shown_row_;
  player_.advance(wall_dt_s);
  const std::size_t row = player_.row();
  const bool jumped = player_.jumps() != seen_jumps_ || first_;
  if (jumped) {
    seen_jumps_ = player_.jumps();
    rebuild(history, log);
  } else {
    for (std::size_t r = before + 1; r <= row; ++r) feed_history(r, history);
  }
  // The log: every event up to the row shown, in order.
  while (next_event_ < recording_.events.size() && recording_.events[next_event_].row <= row) {
    const RecordedEvent& e = recording_.events[next_event_++];
    ControlEvent c;
    c.t_s = e.t_s;
    c.tick = e.tick;
    c.kind = e.kind;
    c.set_text(e.text);
    log.add(c);
  }
  const bool changed = first_ || jumped || row != before;
  first_ = false;
  shown_row_ = row;
  if (changed) replay_snapshot(recording_, row, snapshot_);
  return changed;
}

void ReplaySession::describe(ReplayBar& bar) const {
  bar.active = true;
  bar.t_s = player_.t_s();
  bar.start_s = recording_.start_s();
  bar.end_s = recording_.end_s();
  bar.speed = player_.speed();
  bar.playing = player_.playing();
  bar.tick = recording_.empty() ? 0 : recording_.rows[player_.row()].tick;
  if (bar.events.size() != recording_.events.size()) {
    bar.events.clear();
    for (const RecordedEvent& e : recording_.events) bar.events.emplace_back(e.t_s, e.kind);
  }
}

std::vector<SourceInfo> replay_sources(const Recording& recording,
                                       const std::vector<GaitSpec>& gaits,
                                       const std::vector<SequenceSpec>& sequences) {
  std::vector<SourceInfo> out;
  for (std::size_t s = 0; s < recording.source_names.size(); ++s) {
    const std::string& name = recording.source_names[s];
    std::vector<std::string> paths;
    if (s < recording.source_params.size()) {
      for (const std::size_t p : recording.source_params[s]) {
        paths.push_back(recording.param_columns[p]);
      }
    }
    const auto gait =
        std::find_if(gaits.begin(), gaits.end(), [&](const GaitSpec& g) { return g.name == name; });
    const auto sequence = std::find_if(sequences.begin(), sequences.end(),
                                       [&](const SequenceSpec& q) { return q.name == name; });
    SourceInfo info;
    if (gait != gaits.end()) {
      info = gait_source(*gait, paths);
    } else if (sequence != sequences.end()) {
      info = sequence_source(*sequence);
      // The recording's parameters in its order, each with the file's range when it has one.
      info.param_ranges.clear();
      for (const std::string& p : paths) {
        const auto it = std::find_if(sequence->params.begin(), sequence->params.end(),
                                     [&](const SequenceParam& q) { return q.name == p; });
        info.param_ranges.push_back(it != sequence->params.end() ? it->range : ParamRange{});
      }
      info.param_paths = paths;
    } else {
      info.name = name;
      info.description = "(not in the gait folder: as recorded)";
      info.param_paths = paths;
      info.param_ranges.assign(paths.size(), ParamRange{});
    }
    info.kind = s < recording.source_kinds.size() ? recording.source_kinds[s] : "gait";
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace snake
