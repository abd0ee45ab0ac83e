// gait.save from the console: the tuned gait written beside its file, overwriting on a second
// press.
#include <algorithm>
#include <exception>
#include <filesystem>

#include "snake/tui/key_handler.hpp"

namespace snake {
namespace {

Command action(ActionId id, std::string_view text = {}) {
  Command c;
  c.action = id;
  c.set_text(text);
  return c;
}

/// `text` cut to fit a Command's text (record.mark), marked as cut.
std::string fit_command_text(std::string text) {
  constexpr std::size_t kMax = Command::kTextCapacity - 1;
  if (text.size() > kMax) text = text.substr(0, kMax - 3) + "...";
  return text;
}

}  // namespace

void KeyHandler::save_gait(const std::string& chord, const LoopSnapshot& s, double now_s) {
  constexpr int kSave = static_cast<int>(ActionId::GaitSave);
  if (!hooks_.save_gait) {
    notice("saving is not available", now_s, kNoticeS);
    return;
  }
  if (s.gait >= info_.sources.size()) return;
  if (info_.sources[s.gait].is_sequence()) {
    notice("gait.save saves gaits: a sequence is saved from teach-in", now_s, kNoticeS);
    return;
  }
  const bool overwrite = guard_.asking(kSave, now_s);
  clear_question();
  const std::size_t n = std::min(s.param_count, s.param_value.size());
  const std::vector<double> values(s.param_value.begin(),
                                   s.param_value.begin() + static_cast<std::ptrdiff_t>(n));
  GaitSaveResult r;
  try {
    r = hooks_.save_gait(s.gait, values, overwrite);
  } catch (const std::exception& e) {
    r.status = GaitSaveResult::Status::Failed;
    r.message = e.what();
  }
  const std::string file = r.path.empty() ? info_.sources[s.gait].name + "-tuned.toml"
                                          : std::filesystem::path(r.path).filename().string();
  ControlEvent line;
  line.t_s = s.t_s;
  line.tick = s.tick;
  switch (r.status) {
    case GaitSaveResult::Status::Exists:
      guard_.ask(kSave, now_s);
      notice(file + " exists: press " + chord + " again within 1 s to overwrite", now_s,
             guard_.window_s());
      notice_is_question_ = true;
      return;
    case GaitSaveResult::Status::Saved: {
      std::string changes;
      for (const std::string& c : r.changes) changes += (changes.empty() ? "" : ", ") + c;
      if (changes.empty()) changes = "no changes";
      // The recording gets the short form (a command's text is short), the log everything.
      const std::string where = r.path.size() <= 48 ? r.path : file;
      submit(action(ActionId::RecordMark,
                    fit_command_text("saved tuned gait to " + where + ": " + changes)));
      line.kind = EventKind::Action;
      line.set_text("gait.save: saved tuned gait to " + r.path + ": " + changes +
                    (r.message.empty() ? "" : " (" + r.message + ")"));
      log_.add(line);
      notice("saved " + file, now_s, kNoticeS);
      return;
    }
    case GaitSaveResult::Status::Failed:
      submit(action(ActionId::RecordMark, fit_command_text("gait.save failed: " + r.message)));
      line.kind = EventKind::Warning;
      line.set_text("gait.save failed: " + r.message);
      log_.add(line);
      notice("saving failed: see the log", now_s, kNoticeS);
      return;
  }
}

}  // namespace snake
