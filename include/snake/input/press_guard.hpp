#pragma once

namespace snake {

/// The "press it again" question for keys that should not act on a single slip of the finger
/// (disarm or home while a gait runs, quit while armed, overwrite a file): the first press asks,
/// a second press of the same key within the window confirms. Time is passed in (seconds on any
/// steady clock), so the logic is tested without waiting.
class PressGuard {
 public:
  static constexpr double kDefaultWindowS = 1.0;

  explicit PressGuard(double window_s = kDefaultWindowS) : window_s_(window_s) {}

  /// One press of `key` at `now_s`: true when it confirms an open question about the same key
  /// (the question is then closed); otherwise it asks (a new question about `key`, replacing any
  /// other) and returns false.
  bool press(int key, double now_s);
  /// Opens the question about `key` without a press having been counted (a first press whose
  /// need for confirmation was known only afterwards, e.g. the file turned out to exist).
  void ask(int key, double now_s);
  /// Whether a question is open at `now_s` (the window has not yet passed).
  bool asking(double now_s) const;
  /// Whether the open question is about `key`.
  bool asking(int key, double now_s) const { return asking(now_s) && key_ == key; }
  /// Forgets the question (another key was pressed, the situation changed).
  void cancel() { open_ = false; }
  double window_s() const { return window_s_; }

 private:
  double window_s_;
  bool open_ = false;
  int key_ = 0;
  double asked_at_s_ = 0.0;
};

}  // namespace snake
