// The key handler's replay part: replay.* keys move the replay, the seek prompt, and the refusal
// of everything that would move a robot (a replay sends nothing to any servo).
#include <string>

#include "snake/replay/replay_player.hpp"
#include "snake/tui/key_handler.hpp"

namespace snake {

bool KeyHandler::refused_in_replay(const Command& c, double now_s) {
  if (!ui_.replay.active) return false;
  const ActionId a = c.action;
  if (a == ActionId::AppQuit) return false;
  const bool robot = !is_ui_action(a);
  if (!robot && a != ActionId::UiMark && a != ActionId::UiTeach && a != ActionId::GaitSave) {
    return false;
  }
  const std::string name(action_info(a).name);
  notice(robot ? "REPLAY: nothing is sent to servos (" + name + " ignored)"
               : "REPLAY: " + name + " needs a live console",
         now_s, kNoticeS);
  return true;
}

void KeyHandler::replay_action(ActionId id, double now_s) {
  if (!ui_.replay.active) {
    notice(
        std::string(action_info(id).name) + ": only in a replay (snake-console --replay FILE.csv)",
        now_s, kNoticeS);
    return;
  }
  if (id == ActionId::ReplaySeek) {
    open_prompt(PromptFor::Seek, "go to (s, m:ss, +s or -s): ");
    return;
  }
  Command c;
  c.action = id;
  submit(c);
}

void KeyHandler::replay_seek(const std::string& text, double now_s) {
  const std::optional<double> t = parse_seek_time(text, ui_.replay.t_s);
  if (!t) {
    notice("not a time: '" + text + "' (seconds, m:ss, +s or -s)", now_s, kNoticeS);
    return;
  }
  Command c;
  c.action = ActionId::ReplaySeek;
  c.value = *t;
  submit(c);
}

}  // namespace snake
