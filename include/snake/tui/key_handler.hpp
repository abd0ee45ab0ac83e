#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>

#include "snake/control/actions.hpp"
#include "snake/control/loop_snapshot.hpp"
#include "snake/input/keymap.hpp"
#include "snake/input/kitty_keys.hpp"
#include "snake/input/press_guard.hpp"
#include "snake/tui/console_app.hpp"
#include "snake/tui/teach_session.hpp"
#include "snake/view/console_view.hpp"
#include "snake/view/log_book.hpp"

namespace snake {

/// Where the key handler's commands go: the control loop in the console, a list in tests.
struct KeyOutput {
  std::function<void(const Command&)> submit;  ///< queue a command
  std::function<void()> estop;                 ///< the stop: an atomic flag, never queued
};

/// Everything the UI thread does with a key: the active keymap's actions, the overlays (help,
/// gait picker, log, servo detail), the typed mark, the two-press guards, gait.save. No curses:
/// the terminal adapter turns bytes into KeyEvents, this turns KeyEvents into commands and
/// UiState. Time (`now_s`, any steady clock in seconds) is passed in.
///
/// In every overlay and while a mark is typed, the stop key stops. In help, picker, log and
/// detail view, motion.clear_fault, motion.stop and app.quit act too. Help closes on any key;
/// the keys that only change the view (ui.log, ui.gait_picker, ui.servo_detail, ui.mark) then
/// open theirs, and keys that would move the robot or change the gait only close it (a key
/// pressed to dismiss the help must not start anything).
class KeyHandler {
 public:
  /// Seconds a notice that is not a question stays in the status line.
  static constexpr double kNoticeS = 3.0;
  /// The detail view re-reads the selected servo this often.
  static constexpr double kInspectEveryS = 1.0;
  /// Seconds to confirm motion.start of a recorded run on the robot (a source of kind "replay"):
  /// a longer question than the others, read before the robot repeats a whole run.
  static constexpr double kPlayConfirmS = 2.0;

  KeyHandler(KeyOutput out, const ConsoleInfo& info, const Keymap& keymap, UiState& ui,
             LogBook& log, ConsoleHooks hooks = {});

  void handle(const KeyEvent& key, const LoopSnapshot& snapshot, double now_s);
  /// A command from another input device (the gamepad), carried out as its bound key would be:
  /// the stop at once, ui.* on the screen, servo actions without an id on the selected servo.
  /// The keyboard's two-press guards do not apply: the pad has its deadman.
  void external(const Command& command, const LoopSnapshot& snapshot, double now_s);
  /// Once per frame: notices and questions run out, the detail view's reads keep coming.
  /// Returns true when the screen changed.
  bool tick(const LoopSnapshot& snapshot, double now_s);
  /// Rows the screen has (a page of the log view).
  void set_screen_rows(int rows) { screen_rows_ = rows; }

 private:
  void release(const KeyEvent& key);
  bool repeats(const Binding& b) const;
  void act(const Binding& b, const KeyEvent& key, const LoopSnapshot& s, double now_s);
  bool guarded(ActionId action, const std::string& chord, const LoopSnapshot& s, double now_s);
  void ui_action(ActionId id, const LoopSnapshot& s, double now_s);
  void help_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s, double now_s);
  void picker_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s, double now_s);
  void log_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s, double now_s);
  void detail_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s, double now_s);
  void prompt_key(const KeyEvent& key, const LoopSnapshot& s, double now_s);
  void open_prompt(PromptFor what, std::string label, std::string text = {});
  // Teach-in (teach_keys.cpp).
  void teach_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s, double now_s);
  void teach_capture(const LoopSnapshot& s, double now_s);
  void teach_play(const Binding& b, const LoopSnapshot& s, double now_s);
  void teach_save_key(const std::string& chord, const LoopSnapshot& s, double now_s);
  void teach_prompted(PromptFor what, const std::string& text, const LoopSnapshot& s, double now_s);
  void teach_save(const SequenceSpec& spec, bool overwrite, const std::string& chord,
                  const LoopSnapshot& s, double now_s);
  void teach_log(EventKind kind, const std::string& text, const LoopSnapshot& s);
  void sync_teach();
  void save_gait(const std::string& chord, const LoopSnapshot& s, double now_s);
  // Replay (replay_keys.cpp).
  /// In a replay, a command for the robot goes nowhere: true (with a notice) when `c` is one.
  bool refused_in_replay(const Command& c, double now_s);
  void replay_action(ActionId id, double now_s);
  void replay_seek(const std::string& text, double now_s);
  // Replay to the robot (issue 14): motion.start of a recorded run asks first.
  bool asks_to_play(ActionId action, const LoopSnapshot& s) const;
  void move_servo_cursor(int step, double now_s);
  void inspect(double now_s);
  void choose_picked();
  void submit(const Command& c) { out_.submit(c); }
  void notice(std::string text, double now_s, double for_s);
  void clear_question();
  int selected_servo_id() const;

  KeyOutput out_;
  const ConsoleInfo& info_;
  const Keymap& keymap_;
  UiState& ui_;
  LogBook& log_;
  ConsoleHooks hooks_;
  PressGuard guard_;
  PressGuard play_guard_{kPlayConfirmS};  ///< motion.start of a recorded run (asks_to_play)
  TeachSession teach_;
  /// The sequence a save found existing: the next press of the save key overwrites it.
  std::optional<SequenceSpec> pending_save_;
  double notice_until_s_ = 0.0;
  bool notice_is_question_ = false;
  double next_inspect_s_ = 0.0;
  int screen_rows_ = 24;
  /// Hold bindings whose key is down (kitty protocol), by physical key: the release ends them.
  std::unordered_map<std::uint32_t, const Binding*> held_;
};

}  // namespace snake
