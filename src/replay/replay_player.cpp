// The replay's position in its recording and the moves the replay keys make.
#include "snake/replay/replay_player.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

namespace snake {
namespace {

constexpr std::array kSpeeds = {0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0};

std::optional<double> parse_number(std::string_view s) {
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

ReplayPlayer::ReplayPlayer(const Recording& recording)
    : recording_(recording), t_s_(recording.start_s()) {}

void ReplayPlayer::advance(double wall_dt_s) {
  if (!playing_ || !std::isfinite(wall_dt_s) || wall_dt_s <= 0.0 || recording_.empty()) return;
  t_s_ = std::min(t_s_ + wall_dt_s * speed_, recording_.end_s());
  row_ = recording_.row_at(t_s_);
  if (row_ + 1 >= recording_.rows.size()) playing_ = false;  // the end: stays on the last row
}

void ReplayPlayer::play() {
  if (recording_.empty()) return;
  // Play at the end starts again from the beginning, as a player does.
  if (row_ + 1 >= recording_.rows.size()) {
    row_ = 0;
    t_s_ = recording_.start_s();
    ++jumps_;
  }
  playing_ = true;
}

void ReplayPlayer::pause() {
  playing_ = false;
  if (!recording_.empty()) t_s_ = recording_.rows[row_].t_s;
}

void ReplayPlayer::toggle() {
  if (playing_) {
    pause();
  } else {
    play();
  }
}

void ReplayPlayer::slower() {
  for (std::size_t i = kSpeeds.size(); i-- > 0;) {
    if (kSpeeds[i] < speed_ - 1e-9) {
      speed_ = kSpeeds[i];
      return;
    }
  }
  speed_ = kMinSpeed;
}

void ReplayPlayer::faster() {
  for (const double s : kSpeeds) {
    if (s > speed_ + 1e-9) {
      speed_ = s;
      return;
    }
  }
  speed_ = kMaxSpeed;
}

bool ReplayPlayer::set_speed(double speed) {
  if (!std::isfinite(speed)) return false;
  speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed);
  return true;
}

void ReplayPlayer::step(long rows) {
  playing_ = false;
  if (recording_.empty()) return;
  const long last = static_cast<long>(recording_.rows.size()) - 1;
  const long to = std::clamp(static_cast<long>(row_) + rows, 0L, last);
  row_ = static_cast<std::size_t>(to);
  t_s_ = recording_.rows[row_].t_s;
  ++jumps_;
}

bool ReplayPlayer::seek(double t_s) {
  if (!std::isfinite(t_s) || recording_.empty()) return false;
  t_s_ = std::clamp(t_s, recording_.start_s(), recording_.end_s());
  row_ = recording_.row_at(t_s_);
  if (!playing_) t_s_ = recording_.rows[row_].t_s;
  ++jumps_;
  return true;
}

bool ReplayPlayer::next_event() {
  for (const RecordedEvent& e : recording_.events) {
    if (e.row > row_) {
      row_ = e.row;
      t_s_ = recording_.rows[row_].t_s;
      ++jumps_;
      return true;
    }
  }
  return false;
}

bool ReplayPlayer::prev_event() {
  for (std::size_t i = recording_.events.size(); i-- > 0;) {
    if (recording_.events[i].row < row_) {
      row_ = recording_.events[i].row;
      t_s_ = recording_.rows[row_].t_s;
      ++jumps_;
      return true;
    }
  }
  return false;
}

std::optional<double> parse_seek_time(std::string_view text, double now_s) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  if (text.front() == '+' || text.front() == '-') {
    const std::optional<double> d = parse_number(text.substr(1));
    if (!d) return std::nullopt;
    const double t = text.front() == '+' ? now_s + *d : now_s - *d;
    return std::isfinite(t) ? std::optional<double>(t) : std::nullopt;
  }
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return parse_number(text);
  const std::optional<double> minutes = parse_number(text.substr(0, colon));
  const std::optional<double> seconds = parse_number(text.substr(colon + 1));
  if (!minutes || !seconds || *minutes < 0 || *seconds < 0 || *seconds >= 60 ||
      *minutes != std::floor(*minutes)) {
    return std::nullopt;
  }
  return *minutes * 60.0 + *seconds;
}

}  // namespace snake
