// The console's key handling: key events -> commands for the loop and the UI's own state.
#include "snake/tui/key_handler.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>

namespace snake {
namespace {

Command action(ActionId id, std::string_view text = {}) {
  Command c;
  c.action = id;
  c.set_text(text);
  return c;
}

bool moving(const LoopSnapshot& s) {
  return s.state == MotionState::Running || s.state == MotionState::Stopping;
}

/// Keys that act in every overlay: stops and the way out.
bool acts_everywhere(ActionId a) {
  return a == ActionId::MotionStop || a == ActionId::MotionClearFault || a == ActionId::AppQuit;
}

/// Keys that only switch the view: from the help they open theirs.
bool opens_a_view(ActionId a) {
  return a == ActionId::UiLog || a == ActionId::UiGaitPicker || a == ActionId::UiServoDetail ||
         a == ActionId::UiMark || a == ActionId::UiTeach || a == ActionId::UiWorld ||
         a == ActionId::UiPlot || a == ActionId::UiPlotSignal || a == ActionId::UiPlotScale ||
         a == ActionId::UiPlotSpan;
}

PlotSignals next_signals(PlotSignals p) {
  switch (p) {
    case PlotSignals::Angles:
      return PlotSignals::TrackingError;
    case PlotSignals::TrackingError:
      return PlotSignals::Current;
    case PlotSignals::Current:
      return PlotSignals::Temperature;
    case PlotSignals::Temperature:
      return PlotSignals::Parameter;
    case PlotSignals::Parameter:
      return PlotSignals::Lateness;
    case PlotSignals::Lateness:
      return PlotSignals::Angles;
  }
  return PlotSignals::Angles;
}

/// What the plot shows, for the notice: "angles of servo 3 (id 4)", "loop lateness".
std::string plot_what(const PlotSettings& p, const ConsoleInfo& info, const LoopSnapshot& s,
                      const UiState& ui) {
  const std::size_t modules = s.feedback.size();
  const std::size_t m = modules > 0 ? std::min(ui.servo_cursor, modules - 1) : 0;
  std::string servo = "servo " + std::to_string(m);
  if (info.robot != nullptr && m < info.robot->modules.size()) {
    servo += " (id " + std::to_string(info.robot->modules[m].servo_id) + ")";
  }
  switch (p.signals) {
    case PlotSignals::Angles:
      return "angles of " + servo;
    case PlotSignals::TrackingError:
      return "tracking error of " + servo;
    case PlotSignals::Current:
      return "current of " + servo;
    case PlotSignals::Temperature:
      return "temperature of " + servo;
    case PlotSignals::Parameter: {
      const std::vector<std::string>* paths =
          s.gait < info.sources.size() ? &info.sources[s.gait].param_paths : nullptr;
      if (paths == nullptr || paths->empty()) return "gait parameter (none)";
      return "gait parameter " + (*paths)[std::min(ui.param_cursor, paths->size() - 1)];
    }
    case PlotSignals::Lateness:
      return "loop lateness";
  }
  return "";
}

/// The notice after a plot key: what is shown, how, and how to show it when hidden.
std::string plot_notice(const PlotSettings& p, const ConsoleInfo& info, const LoopSnapshot& s,
                        const UiState& ui, const Keymap& keymap) {
  std::string text = "plot: " + plot_what(p, info, s, ui) + ", " +
                     (p.autoscale ? "autoscale" : "fixed range") + ", last " +
                     std::to_string(static_cast<int>(p.span_s)) + " s";
  if (!p.shown) {
    const std::string chord = keymap.chord_for(ActionId::UiPlot);
    text += chord.empty() ? " (hidden)" : " (hidden: " + chord + " shows it)";
  }
  return text;
}

LogFilter next_filter(LogFilter f) {
  switch (f) {
    case LogFilter::All:
      return LogFilter::Faults;
    case LogFilter::Faults:
      return LogFilter::Warnings;
    case LogFilter::Warnings:
      return LogFilter::Actions;
    case LogFilter::Actions:
      return LogFilter::Marks;
    case LogFilter::Marks:
      return LogFilter::All;
  }
  return LogFilter::All;
}

}  // namespace

KeyHandler::KeyHandler(KeyOutput out, const ConsoleInfo& info, const Keymap& keymap, UiState& ui,
                       LogBook& log, ConsoleHooks hooks)
    : out_(std::move(out)),
      info_(info),
      keymap_(keymap),
      ui_(ui),
      log_(log),
      hooks_(std::move(hooks)) {}

void KeyHandler::handle(const KeyEvent& key, const LoopSnapshot& s, double now_s) {
  if (key.type == KeyEventType::Release) {
    release(key);
    return;
  }
  const Binding* b = key.chord.empty() ? nullptr : keymap_.find(key.chord);
  // The stop comes first, everywhere, also while typing: an atomic flag, never a queued message.
  if (b != nullptr && b->command.action == ActionId::MotionEstop) {
    out_.estop();
    clear_question();
    return;
  }
  if (ui_.prompt_active) {
    prompt_key(key, s, now_s);
    return;
  }
  if (key.type == KeyEventType::Repeat) {
    // An auto-repeat is no second press: a held `A` must not answer its own question.
    const std::string& k = key.chord;
    const bool scrolling =
        ui_.overlay == Overlay::Log && (k == "up" || k == "down" || k == "pgup" || k == "pgdn");
    if (!scrolling && (b == nullptr || !repeats(*b))) return;
  }
  // Any other key closes an open question: the second press must follow the first.
  if (guard_.asking(now_s) &&
      (b == nullptr || !guard_.asking(static_cast<int>(b->command.action), now_s))) {
    clear_question();
  }
  if (play_guard_.asking(now_s) && (b == nullptr || b->command.action != ActionId::MotionStart)) {
    clear_question();
  }
  switch (ui_.overlay) {
    case Overlay::Help:
      help_key(b, key, s, now_s);
      return;
    case Overlay::GaitPicker:
      picker_key(b, key, s, now_s);
      return;
    case Overlay::Log:
      log_key(b, key, s, now_s);
      return;
    case Overlay::ServoDetail:
    case Overlay::InputTester:  // a page like the detail view: esc closes, the keys act
      detail_key(b, key, s, now_s);
      return;
    case Overlay::Teach:
      teach_key(b, key, s, now_s);
      return;
    case Overlay::None:
      break;
  }
  if (b != nullptr) act(*b, key, s, now_s);
}

bool KeyHandler::tick(const LoopSnapshot& s, double now_s) {
  (void)s;
  bool changed = false;
  if (!ui_.notice.empty() && now_s > notice_until_s_) {
    ui_.notice.clear();
    notice_is_question_ = false;
    changed = true;
  }
  if (ui_.overlay == Overlay::ServoDetail && now_s >= next_inspect_s_) inspect(now_s);
  return changed;
}

void KeyHandler::release(const KeyEvent& key) {
  const auto it = held_.find(key.key);
  const Binding* b = it != held_.end() ? it->second : nullptr;
  if (it != held_.end()) held_.erase(it);
  if (b == nullptr) return;
  Command c = b->command;
  c.released = true;  // the lease ends now, not when it times out
  submit(c);
}

bool KeyHandler::repeats(const Binding& b) const {
  if (b.mode == BindingMode::Hold) return true;
  switch (b.command.action) {
    case ActionId::UiParamNext:
    case ActionId::UiParamPrev:
    case ActionId::UiParamIncrease:
    case ActionId::UiParamDecrease:
    case ActionId::UiScrollUp:
    case ActionId::UiScrollDown:
    case ActionId::UiServoPrev:
    case ActionId::UiServoNext:
    case ActionId::GaitIncrease:
    case ActionId::GaitDecrease:
    case ActionId::GaitFaster:
    case ActionId::GaitSlower:
    case ActionId::SteerLeft:
    case ActionId::SteerRight:
    // A held jog key walks the joint on step by step (the limiter keeps it at the joint's speed).
    case ActionId::ServoJogUp:
    case ActionId::ServoJogDown:
      return true;
    default:
      return false;
  }
}

void KeyHandler::act(const Binding& b, const KeyEvent& key, const LoopSnapshot& s, double now_s) {
  Command c = b.command;
  if (refused_in_replay(c, now_s)) return;
  if (c.action == ActionId::GaitSave) {
    save_gait(key.chord, s, now_s);
    return;
  }
  if (is_ui_action(c.action)) {
    ui_action(c.action, s, now_s);
    return;
  }
  // --- replay to the robot (issue 14): playing a recorded run on the robot asks first ---
  if (!ui_.replay.active && asks_to_play(c.action, s)) {
    if (key.type == KeyEventType::Repeat) return;  // a held key's repeat is no second press
    if (!play_guard_.press(static_cast<int>(c.action), now_s)) {
      char window[16];
      std::snprintf(window, sizeof window, "%g", play_guard_.window_s());
      notice("play the recorded run on the robot? press " + key.chord + " again within " + window +
                 " s",
             now_s, play_guard_.window_s());
      notice_is_question_ = true;
      return;
    }
    clear_question();
  }
  // A replay has no robot to guard: quit leaves at once.
  if (!ui_.replay.active && !guarded(c.action, key.chord, s, now_s)) return;
  switch (c.action) {
    case ActionId::ServoReboot:
    case ActionId::ServoPing:
    case ActionId::ServoLed:
    case ActionId::ServoTorque:
    case ActionId::ServoInspect:
    case ActionId::ServoJogUp:
    case ActionId::ServoJogDown:
      if (c.servo_id < 0) c.servo_id = selected_servo_id();
      if (c.servo_id < 0) {
        notice("no servo selected", now_s, kNoticeS);
        return;
      }
      break;
    default:
      break;
  }
  if (b.mode == BindingMode::Hold && key.key != 0) held_[key.key] = &b;
  submit(c);
}

bool KeyHandler::guarded(ActionId a, const std::string& chord, const LoopSnapshot& s,
                         double now_s) {
  const char* question = nullptr;
  if ((a == ActionId::MotionDisarm || a == ActionId::MotionHome) && moving(s)) {
    question = a == ActionId::MotionDisarm ? "disarm" : "home";
  } else if (a == ActionId::AppQuit && s.torque_on) {
    question = "quit";
  } else {
    return true;
  }
  if (guard_.press(static_cast<int>(a), now_s)) {
    clear_question();
    return true;
  }
  const std::string why = a == ActionId::AppQuit ? "armed" : "gait running";
  notice(why + ": press " + chord + " again within 1 s to " + question, now_s, guard_.window_s());
  notice_is_question_ = true;
  return false;
}

/// motion.start of a source of kind "replay" that would begin or resume it (armed, or stopping):
/// a start that the loop would refuse (disarmed, latched) or ignore (running) goes through
/// unasked, for the loop to say so.
bool KeyHandler::asks_to_play(ActionId a, const LoopSnapshot& s) const {
  if (a != ActionId::MotionStart) return false;
  if (s.state != MotionState::Armed && s.state != MotionState::Stopping) return false;
  return s.gait < info_.sources.size() && info_.sources[s.gait].kind == "replay";
}

void KeyHandler::ui_action(ActionId id, const LoopSnapshot& s, double now_s) {
  const std::vector<std::string>* paths =
      s.gait < info_.sources.size() ? &info_.sources[s.gait].param_paths : nullptr;
  const std::size_t count = paths != nullptr ? paths->size() : 0;
  switch (id) {
    case ActionId::UiHelp:
      ui_.overlay = ui_.overlay == Overlay::Help ? Overlay::None : Overlay::Help;
      break;
    case ActionId::UiGaitPicker:
      ui_.overlay = Overlay::GaitPicker;
      ui_.picker_cursor = s.gait;
      break;
    case ActionId::UiParamNext:
      if (count > 0) ui_.param_cursor = (ui_.param_cursor + 1) % count;
      break;
    case ActionId::UiParamPrev:
      if (count > 0) ui_.param_cursor = (ui_.param_cursor + count - 1) % count;
      break;
    case ActionId::UiParamIncrease:
    case ActionId::UiParamDecrease:
      // The view draws a cursor past the end (left by a source with more parameters) on the
      // last row: that is the one the operator sees selected.
      if (count > 0) ui_.param_cursor = std::min(ui_.param_cursor, count - 1);
      if (ui_.param_cursor < count) {
        submit(action(
            id == ActionId::UiParamIncrease ? ActionId::GaitIncrease : ActionId::GaitDecrease,
            (*paths)[ui_.param_cursor]));
      }
      break;
    case ActionId::UiScrollUp:
      ui_.table_scroll = ui_.table_scroll > 4 ? ui_.table_scroll - 4 : 0;
      break;
    case ActionId::UiScrollDown: {
      const std::size_t modules = s.goal_deg.size();
      ui_.table_scroll = std::min(ui_.table_scroll + 4, modules > 0 ? modules - 1 : 0);
      break;
    }
    case ActionId::UiServoPrev:
      move_servo_cursor(-1, now_s);
      break;
    case ActionId::UiServoNext:
      move_servo_cursor(+1, now_s);
      break;
    case ActionId::UiServoDetail:
      if (ui_.overlay == Overlay::ServoDetail) {
        ui_.overlay = Overlay::None;
      } else {
        ui_.overlay = Overlay::ServoDetail;
        inspect(now_s);
      }
      break;
    case ActionId::UiInputTester:
      ui_.overlay = ui_.overlay == Overlay::InputTester ? Overlay::None : Overlay::InputTester;
      break;
    case ActionId::UiLog:
      if (ui_.overlay == Overlay::Log) {
        ui_.overlay = Overlay::None;
      } else {
        ui_.overlay = Overlay::Log;
        ui_.log_scroll = 0;
        ui_.findings_acknowledged = true;  // the operator has seen the whole log
      }
      break;
    case ActionId::UiMark: {
      // The stop key still stops while typing: a printable one cannot be typed, and says so.
      const std::string stop = keymap_.chord_for(ActionId::MotionEstop);
      const bool printable_stop = stop == "space" || stop.size() == 1;
      open_prompt(PromptFor::Mark, printable_stop ? "mark (" + stop + " = STOP): " : "mark: ");
      break;
    }
    case ActionId::UiWorld:
      // A pane of the main screen, not an overlay: what else is open stays open.
      ui_.world_view = !ui_.world_view;
      break;
    // The strip charts are a pane too; the settings change also while hidden (the notice says
    // so), and every key says what the pane now shows.
    case ActionId::UiPlot:
      ui_.plot.shown = !ui_.plot.shown;
      notice(ui_.plot.shown ? plot_notice(ui_.plot, info_, s, ui_, keymap_) : "plot hidden", now_s,
             kNoticeS);
      break;
    case ActionId::UiPlotSignal:
      ui_.plot.signals = next_signals(ui_.plot.signals);
      notice(plot_notice(ui_.plot, info_, s, ui_, keymap_), now_s, kNoticeS);
      break;
    case ActionId::UiPlotScale:
      ui_.plot.autoscale = !ui_.plot.autoscale;
      notice(plot_notice(ui_.plot, info_, s, ui_, keymap_), now_s, kNoticeS);
      break;
    case ActionId::UiPlotSpan:
      ui_.plot.span_s = ui_.plot.span_s < 29.5 ? 30.0 : ui_.plot.span_s < 59.5 ? 60.0 : 10.0;
      notice(plot_notice(ui_.plot, info_, s, ui_, keymap_), now_s, kNoticeS);
      break;
    case ActionId::UiTeach:
      if (ui_.overlay == Overlay::Teach) {
        ui_.overlay = Overlay::None;  // the keyframes stay for the next visit
      } else {
        ui_.overlay = Overlay::Teach;
        sync_teach();
      }
      break;
    default:
      if (is_replay_action(id)) replay_action(id, now_s);
      break;
  }
}

void KeyHandler::help_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s,
                          double now_s) {
  ui_.overlay = Overlay::None;
  if (b == nullptr) return;
  const ActionId a = b->command.action;
  if (acts_everywhere(a) || opens_a_view(a)) act(*b, key, s, now_s);
}

void KeyHandler::picker_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s,
                            double now_s) {
  const std::size_t count = info_.sources.size();
  if (key.chord == "enter") {
    choose_picked();
    ui_.overlay = Overlay::None;
    return;
  }
  if (key.chord == "esc") {  // as in every overlay: esc closes, whatever the keymap binds to it
    ui_.overlay = Overlay::None;
    return;
  }
  if (b == nullptr) return;
  switch (b->command.action) {
    case ActionId::UiParamNext:
    case ActionId::GaitNext:
      ui_.picker_cursor = count == 0 ? 0 : (ui_.picker_cursor + 1) % count;
      return;
    case ActionId::UiParamPrev:
    case ActionId::GaitPrev:
      ui_.picker_cursor = count == 0 ? 0 : (ui_.picker_cursor + count - 1) % count;
      return;
    case ActionId::UiGaitPicker:
      ui_.overlay = Overlay::None;
      return;
    case ActionId::MotionStart:
      // The picker only selects: starting is a separate, deliberate press.
      choose_picked();
      ui_.overlay = Overlay::None;
      return;
    default:
      if (acts_everywhere(b->command.action)) act(*b, key, s, now_s);
      return;
  }
}

void KeyHandler::log_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s,
                         double now_s) {
  const std::size_t page = static_cast<std::size_t>(std::max(1, screen_rows_ - 4));
  const std::size_t most = log_.size() > 0 ? log_.size() - 1 : 0;
  // The keymap's own cursor and scroll keys scroll too (j/k and ctrl+u/ctrl+d in vim's).
  std::string k = key.chord;
  if (b != nullptr) {
    switch (b->command.action) {
      case ActionId::UiParamPrev:
        k = "up";
        break;
      case ActionId::UiParamNext:
        k = "down";
        break;
      case ActionId::UiScrollUp:
        k = "pgup";
        break;
      case ActionId::UiScrollDown:
        k = "pgdn";
        break;
      default:
        break;
    }
  }
  if (k == "up") {
    ui_.log_scroll = std::min(most, ui_.log_scroll + 1);
  } else if (k == "down") {
    ui_.log_scroll = ui_.log_scroll > 0 ? ui_.log_scroll - 1 : 0;
  } else if (k == "pgup") {
    ui_.log_scroll = std::min(most, ui_.log_scroll + page);
  } else if (k == "pgdn") {
    ui_.log_scroll = ui_.log_scroll > page ? ui_.log_scroll - page : 0;
  } else if (k == "home") {
    ui_.log_scroll = most;
  } else if (k == "end") {
    ui_.log_scroll = 0;
  } else if (k == "f") {
    ui_.log_filter = next_filter(ui_.log_filter);
    ui_.log_scroll = 0;
  } else if (k == "esc" || k == "enter") {
    ui_.overlay = Overlay::None;
  } else if (b != nullptr) {
    const ActionId a = b->command.action;
    if (a == ActionId::UiLog) {
      ui_.overlay = Overlay::None;
    } else if (acts_everywhere(a) || a == ActionId::UiMark || a == ActionId::UiHelp) {
      act(*b, key, s, now_s);
    }
  }
}

void KeyHandler::detail_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s,
                            double now_s) {
  if (key.chord == "esc" || (key.chord == "enter" && b == nullptr)) {
    ui_.overlay = Overlay::None;
    return;
  }
  // The detail view is the selected servo's page: every key acts as on the main screen (the
  // servo keys on the servo shown, the cursor keys move to the next one), ui.servo_detail closes.
  if (b != nullptr) act(*b, key, s, now_s);
}

void KeyHandler::open_prompt(PromptFor what, std::string label, std::string text) {
  ui_.prompt_active = true;
  ui_.prompt_for = what;
  ui_.prompt_label = std::move(label);
  ui_.prompt_text = std::move(text);
}

void KeyHandler::prompt_key(const KeyEvent& key, const LoopSnapshot& s, double now_s) {
  const std::string& k = key.chord;
  if (k == "esc") {
    ui_.prompt_active = false;
    ui_.prompt_text.clear();
  } else if (k == "enter") {
    const PromptFor what = ui_.prompt_for;
    const std::string text = std::move(ui_.prompt_text);
    ui_.prompt_active = false;
    ui_.prompt_text.clear();
    if (what == PromptFor::Mark) {
      if (!text.empty()) submit(action(ActionId::RecordMark, text));
    } else if (what == PromptFor::Seek) {
      replay_seek(text, now_s);
    } else {
      teach_prompted(what, text, s, now_s);
    }
  } else if (k == "backspace") {
    if (!ui_.prompt_text.empty()) ui_.prompt_text.pop_back();
  } else if (ui_.prompt_text.size() + 1 < Command::kTextCapacity) {
    // Marks are ASCII: the recording is a CSV read by many tools. Names and times have no spaces.
    if (k == "space" && ui_.prompt_for == PromptFor::Mark) ui_.prompt_text += ' ';
    if (k.size() == 1) ui_.prompt_text += k;
  }
}

void KeyHandler::move_servo_cursor(int step, double now_s) {
  const std::size_t modules = info_.robot != nullptr ? info_.robot->module_count() : 0;
  if (modules == 0) return;
  if (step < 0 && ui_.servo_cursor > 0) --ui_.servo_cursor;
  if (step > 0 && ui_.servo_cursor + 1 < modules) ++ui_.servo_cursor;
  ui_.servo_cursor = std::min(ui_.servo_cursor, modules - 1);
  // Keep the cursor in the table: above the first row shown scrolls up (the view scrolls down).
  ui_.table_scroll = std::min(ui_.table_scroll, ui_.servo_cursor);
  if (ui_.overlay == Overlay::ServoDetail) inspect(now_s);
}

void KeyHandler::inspect(double now_s) {
  next_inspect_s_ = now_s + kInspectEveryS;
  const int id = selected_servo_id();
  if (id < 0) return;
  Command c = action(ActionId::ServoInspect);
  c.servo_id = id;
  submit(c);
}

void KeyHandler::choose_picked() {
  if (ui_.picker_cursor < info_.sources.size()) {
    submit(action(ActionId::GaitSelect, info_.sources[ui_.picker_cursor].name));
  }
}

void KeyHandler::notice(std::string text, double now_s, double for_s) {
  ui_.notice = std::move(text);
  notice_until_s_ = now_s + for_s;
  notice_is_question_ = false;
}

void KeyHandler::clear_question() {
  guard_.cancel();
  play_guard_.cancel();
  if (notice_is_question_) {
    ui_.notice.clear();
    notice_is_question_ = false;
  }
}

void KeyHandler::external(const Command& command, const LoopSnapshot& s, double now_s) {
  Command c = command;
  if (c.action == ActionId::MotionEstop) {
    out_.estop();
    return;
  }
  if (c.action == ActionId::GaitSave) {
    save_gait(keymap_.chord_for(ActionId::GaitSave), s, now_s);
    return;
  }
  if (is_ui_action(c.action)) {
    ui_action(c.action, s, now_s);
    return;
  }
  const ActionArgs args = action_info(c.action).args;
  if (args == ActionArgs::ServoId && c.servo_id < 0) {
    c.servo_id = selected_servo_id();
    if (c.servo_id < 0) {
      notice("no servo selected", now_s, kNoticeS);
      return;
    }
  }
  submit(c);
}

int KeyHandler::selected_servo_id() const {
  if (info_.robot == nullptr || ui_.servo_cursor >= info_.robot->module_count()) return -1;
  return info_.robot->modules[ui_.servo_cursor].servo_id;
}

}  // namespace snake
