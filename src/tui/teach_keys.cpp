// Teach-in's keys: capture, select, reorder, delete, time, play slowly and save taught keyframes.
#include <algorithm>
#include <exception>
#include <filesystem>
#include <utility>

#include "snake/tui/key_handler.hpp"

namespace snake {
namespace {

std::string seconds_text(double s) {
  std::string t = std::to_string(s);
  while (t.size() > 1 && t.back() == '0') t.pop_back();
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t;
}

/// Keys teach-in gives its own meaning, whatever the keymap binds to them (the screen lists
/// them); everything else acts as on the main screen.
bool teach_chord(const std::string& k) {
  return k == "enter" || k == "up" || k == "down" || k == "pgup" || k == "pgdn" || k == "delete" ||
         k == "backspace" || k == "tab" || k == "esc";
}

}  // namespace

void KeyHandler::sync_teach() {
  ui_.teach.keyframes = teach_.keyframes();
  ui_.teach.cursor = teach_.selected();
}

void KeyHandler::teach_key(const Binding* b, const KeyEvent& key, const LoopSnapshot& s,
                           double now_s) {
  const ActionId a = b != nullptr ? b->command.action : ActionId::MotionStop;
  // The keymap's own cursor keys (j/k in vim's) move in the list too.
  std::string k = key.chord;
  if (!teach_chord(k) && b != nullptr && a == ActionId::UiParamPrev) k = "up";
  if (!teach_chord(k) && b != nullptr && a == ActionId::UiParamNext) k = "down";
  if (teach_chord(k)) {
    if (k == "enter") {
      teach_capture(s, now_s);
    } else if (k == "up") {
      teach_.select(teach_.selected() > 0 ? teach_.selected() - 1 : 0);
    } else if (k == "down") {
      teach_.select(teach_.selected() + 1);
    } else if (k == "pgup") {
      teach_.move_up();
    } else if (k == "pgdn") {
      teach_.move_down();
    } else if (k == "delete" || k == "backspace") {
      if (teach_.remove()) notice("keyframe deleted", now_s, kNoticeS);
    } else if (k == "tab") {
      if (teach_.empty()) {
        notice("nothing to time: enter captures a pose first", now_s, kNoticeS);
      } else if (teach_.selected() == 0) {
        // The first keyframe is where the sequence starts: only its hold time counts.
        const TeachKeyframe& f = teach_.keyframes()[0];
        open_prompt(PromptFor::TeachHold,
                    "keyframe 1 hold s (now " + seconds_text(f.hold_s) + "): ");
      } else {
        const std::size_t i = teach_.selected();
        const TeachKeyframe& f = teach_.keyframes()[i];
        open_prompt(PromptFor::TeachMove, "keyframe " + std::to_string(i + 1) + " move s (now " +
                                              seconds_text(f.move_s) + "): ");
      }
    } else if (k == "esc") {
      ui_.overlay = Overlay::None;
    }
    sync_teach();
    return;
  }
  if (b == nullptr) return;
  switch (a) {
    case ActionId::UiTeach:
      ui_.overlay = Overlay::None;
      return;
    case ActionId::MotionStart:
      teach_play(*b, s, now_s);
      return;
    case ActionId::GaitSave:
      teach_save_key(key.chord, s, now_s);
      return;
    default:
      // Arm, disarm, the servo cursor, jogging, one servo's torque, stops: as on the main screen;
      // another page (log, help, detail) leaves teach-in, which keeps its keyframes.
      act(*b, key, s, now_s);
      return;
  }
}

void KeyHandler::teach_capture(const LoopSnapshot& s, double now_s) {
  if (info_.robot == nullptr) return;
  std::string why, note;
  const std::optional<std::vector<double>> pose = present_pose(*info_.robot, s, why, &note);
  if (!pose) {
    notice("not captured: " + why, now_s, kNoticeS);
    return;
  }
  const std::string refused = teach_.capture(*pose);
  if (!refused.empty()) {
    notice("not captured: " + refused, now_s, kNoticeS);
    return;
  }
  const std::string what = "keyframe " + std::to_string(teach_.selected() + 1) + " captured" +
                           (s.torque_on ? " (the pose it holds)" : " (the pose it reads)");
  notice(note.empty() ? what : what + "; " + note, now_s, kNoticeS);
}

void KeyHandler::teach_play(const Binding& b, const LoopSnapshot& s, double now_s) {
  if (b.mode == BindingMode::Hold) {
    const std::string toggle = keymap_.chord_for(ActionId::MotionStart);
    notice("teach-in plays with a latched start" +
               (toggle.empty() || toggle == b.chord ? std::string() : " (" + toggle + ")"),
           now_s, kNoticeS);
    return;
  }
  if (teach_.empty()) {
    notice("nothing to play: enter captures a pose first", now_s, kNoticeS);
    return;
  }
  if (!hooks_.play_sequence || info_.robot == nullptr) {
    notice("playback is not available", now_s, kNoticeS);
    return;
  }
  const std::string name = ui_.teach.saved_as.empty() ? "taught" : ui_.teach.saved_as;
  std::string refused;
  try {
    refused = hooks_.play_sequence(teach_.to_spec(*info_.robot, name), TeachSession::kPlaySpeed);
  } catch (const std::exception& e) {
    refused = e.what();
  }
  if (!refused.empty()) {
    notice("not played: " + refused, now_s, kNoticeS);
    teach_log(EventKind::Warning, "teach-in: not played: " + refused, s);
    return;
  }
  const std::string stop = keymap_.chord_for(ActionId::MotionStop);
  notice("playing " + std::to_string(teach_.size()) + " keyframes at x0.5" +
             (stop.empty() ? std::string() : ": " + stop + " stops"),
         now_s, kNoticeS);
  teach_log(EventKind::Action,
            "teach-in: playing " + std::to_string(teach_.size()) + " keyframes at x0.5", s);
}

void KeyHandler::teach_save_key(const std::string& chord, const LoopSnapshot& s, double now_s) {
  constexpr int kSave = static_cast<int>(ActionId::GaitSave);
  // The second press after "exists": overwrite what was asked about, no new prompt.
  if (pending_save_ && guard_.asking(kSave, now_s)) {
    const SequenceSpec spec = std::move(*pending_save_);
    pending_save_.reset();
    clear_question();
    teach_save(spec, true, chord, s, now_s);
    return;
  }
  pending_save_.reset();
  if (teach_.empty()) {
    notice("nothing to save: enter captures a pose first", now_s, kNoticeS);
    return;
  }
  if (!hooks_.save_sequence) {
    notice("saving is not available", now_s, kNoticeS);
    return;
  }
  open_prompt(PromptFor::TeachName, "save sequence as: ", ui_.teach.saved_as);
}

void KeyHandler::teach_prompted(PromptFor what, const std::string& text, const LoopSnapshot& s,
                                double now_s) {
  if (what == PromptFor::TeachName) {
    if (!valid_sequence_name(text)) {
      notice("not saved: a name is 1 to 40 letters, digits, _ or -, starting with a letter", now_s,
             kNoticeS);
      return;
    }
    for (const SourceInfo& src : info_.sources) {
      if (src.name == text && !src.is_sequence()) {
        notice("not saved: the gait " + text + " has that name", now_s, kNoticeS);
        return;
      }
    }
    if (info_.robot == nullptr) return;
    teach_save(teach_.to_spec(*info_.robot, text), false, keymap_.chord_for(ActionId::GaitSave), s,
               now_s);
    return;
  }
  // A time: empty keeps it; move goes on to hold.
  if (!text.empty()) {
    const std::optional<double> v = parse_seconds(text);
    const std::string refused = !v                             ? "'" + text + "' is not a number"
                                : what == PromptFor::TeachMove ? teach_.set_move_s(*v)
                                                               : teach_.set_hold_s(*v);
    if (!refused.empty()) {
      notice("not set: " + refused, now_s, kNoticeS);
      sync_teach();
      return;
    }
  }
  if (what == PromptFor::TeachMove && !teach_.empty()) {
    const std::size_t i = teach_.selected();
    open_prompt(PromptFor::TeachHold, "keyframe " + std::to_string(i + 1) + " hold s (now " +
                                          seconds_text(teach_.keyframes()[i].hold_s) + "): ");
  }
  sync_teach();
}

void KeyHandler::teach_save(const SequenceSpec& spec, bool overwrite, const std::string& chord,
                            const LoopSnapshot& s, double now_s) {
  constexpr int kSave = static_cast<int>(ActionId::GaitSave);
  SequenceSaveResult r;
  try {
    r = hooks_.save_sequence(spec, overwrite);
  } catch (const std::exception& e) {
    r.status = SequenceSaveResult::Status::Failed;
    r.message = e.what();
  }
  const std::string file =
      r.path.empty() ? spec.name + ".toml" : std::filesystem::path(r.path).filename().string();
  switch (r.status) {
    case SequenceSaveResult::Status::Exists:
      pending_save_ = spec;
      guard_.ask(kSave, now_s);
      notice(file + " exists: press " + chord + " again within 1 s to overwrite", now_s,
             guard_.window_s());
      notice_is_question_ = true;
      return;
    case SequenceSaveResult::Status::Saved:
      ui_.teach.saved_as = spec.name;
      teach_log(EventKind::Action,
                "teach-in: saved " + std::to_string(teach_.size()) + " keyframes as " +
                    (r.path.empty() ? file : r.path) +
                    (r.message.empty() ? std::string() : " (" + r.message + ")"),
                s);
      notice("saved " + file, now_s, kNoticeS);
      return;
    case SequenceSaveResult::Status::Failed:
      teach_log(EventKind::Warning, "teach-in: saving failed: " + r.message, s);
      notice("saving failed: see the log", now_s, kNoticeS);
      return;
  }
}

void KeyHandler::teach_log(EventKind kind, const std::string& text, const LoopSnapshot& s) {
  ControlEvent line;
  line.t_s = s.t_s;
  line.tick = s.tick;
  line.kind = kind;
  line.set_text(text);
  log_.add(line);
}

}  // namespace snake
