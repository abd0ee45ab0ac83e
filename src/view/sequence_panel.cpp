// A running keyframe sequence in the gait panel: its phase, mode, time left, progress and gates.

#include <algorithm>
#include <cmath>
#include <string>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

std::string count_of(std::uint16_t i, std::uint16_t n) {
  return view::cat({view::integer(static_cast<long long>(i) + 1), "/",
                    view::integer(static_cast<long long>(n))});
}

std::string phase_text(const SequenceStatus& s) {
  const std::string name(s.phase_name.data());
  return view::cat({"phase ", count_of(s.phase, s.phase_count), name.empty() ? "" : " ", name});
}

/// "keyframe 2/3", or the gait a gait phase runs ("gait phase: linear_progression").
std::string step_text(const SequenceStatus& s, const LoopSnapshot& snapshot,
                      const ConsoleInfo& info) {
  if (!s.gait_phase) return view::cat({"keyframe ", count_of(s.keyframe, s.keyframe_count)});
  const SourceInfo* source = view::selected_source(info, snapshot);
  if (source == nullptr || s.phase >= source->phase_gaits.size()) return "gait phase";
  return view::cat({"gait phase: ", source->phase_gaits[s.phase]});
}

/// A long key name in its usual short form, for a narrow panel.
std::string_view short_chord(std::string_view chord) {
  if (chord == "backspace") return "bksp";
  if (chord == "delete") return "del";
  if (chord == "insert") return "ins";
  return chord;
}

/// The key for a gate, or the action's name when no key binds it (the console still says how).
std::string key_or_action(const ConsoleInfo& info, std::string_view action, bool brief = false) {
  const std::string_view chord = view::chord_for(info, action);
  if (chord.empty()) return std::string(action);
  return std::string(brief ? short_chord(chord) : chord);
}

std::string gate_keys_text(const ConsoleInfo& info, bool brief) {
  std::string out;
  for (const auto& [action, label] :
       {std::pair{"sequence.next", "next"}, std::pair{"sequence.back", "back"},
        std::pair{"sequence.pause", "pause"}, std::pair{"sequence.abort", "abort"}}) {
    const std::string_view chord = view::chord_for(info, action);
    if (chord.empty()) continue;
    out += view::cat({out.empty() ? "" : "  ", brief ? short_chord(chord) : chord, " ", label});
  }
  return out;
}

/// The first of `full` and `brief` that fits `w` cells (`brief` cut when neither does).
template <typename Make>
std::string fitting(int w, Make make) {
  std::string text = make(false);
  if (text_width(text) <= w) return text;
  return make(true);
}

/// Row one: the phase, with the keyframe after it when both fit in `w`.
struct Heading {
  std::string first, second;  ///< second is empty when it went on the first row
};

Heading heading(const ConsoleInfo& info, const LoopSnapshot& snapshot, int w) {
  const SequenceStatus& s = snapshot.sequence;
  const std::string phase = phase_text(s);
  std::string step = step_text(s, snapshot, info);
  const std::string joined = view::cat({phase, view::glyphs(info.ascii).separator, step});
  if (text_width(joined) <= w - 1) return {joined, {}};
  return {phase, step};
}

}  // namespace

std::string view::gate_keys(const ConsoleInfo& info) {
  return gate_keys_text(info, false);
}

int view::sequence_status_rows(const ConsoleInfo& info, const LoopSnapshot& snapshot, int w) {
  if (!snapshot.sequence.active) return 0;
  const int keys = gate_keys_text(info, false).empty() ? 0 : 1;
  return 3 + keys + (heading(info, snapshot, w).second.empty() ? 0 : 1);
}

int view::draw_sequence_status(TextCanvas& canvas, int x, int y, int w, int h,
                               const ConsoleInfo& info, const LoopSnapshot& snapshot) {
  const SequenceStatus& s = snapshot.sequence;
  const Glyphs& g = glyphs(info.ascii);
  Area area(canvas, x, y, w, h);
  if (w <= 2 || h <= 0 || !s.active) return 0;
  int row = 0;
  auto line = [&](std::string_view text, Role role) {
    if (row >= h) return;
    area.put(1, row, truncate(text, w - 1, g.ellipsis), role);
    ++row;
  };

  const Heading head = heading(info, snapshot, w);
  line(head.first, Role::Title);
  if (!head.second.empty()) line(head.second, Role::Normal);

  // The mode: waiting is the operator's turn, drawn across the whole row so it cannot be missed.
  const std::string next = key_or_action(info, "sequence.next");
  const int room = w - 1;
  const std::string slowed = "slowed to the joint speed";
  bool slowed_shown = !s.stretched;
  if (row < h) {
    // Stopped (or stopping) the sequence keeps its place, but no gate acts until it runs again.
    if (snapshot.state == MotionState::Stopping) {
      line("stopping: coming to rest", Role::Warn);
    } else if (snapshot.state != MotionState::Running && s.mode != SequenceMode::Done) {
      line(cat({"not running: ", key_or_action(info, "motion.start"), " starts it"}), Role::Warn);
    } else if (s.mode == SequenceMode::Waiting) {
      const std::string text = fitting(room, [&](bool brief) {
        std::string t =
            cat({"WAITING FOR YOU: ", key_or_action(info, "sequence.next", brief), " next"});
        if (s.can_back) {
          t += cat({"  ", key_or_action(info, "sequence.back", brief), " back"});
        }
        return t;
      });
      area.fill(0, row, w, 1, U' ', Role::Inverse);
      area.put(1, row, truncate(text, w - 1, g.ellipsis), Role::Inverse);
      ++row;
    } else if (s.mode == SequenceMode::Paused) {
      const std::string text = cat({"PAUSED: ", key_or_action(info, "sequence.pause"), " resumes"});
      line(text, Role::Warn);
    } else if (s.mode == SequenceMode::Done) {
      line("done: holding the last pose", Role::Ok);
    } else {
      std::string text = sequence_mode_name(s.mode);
      if (s.phase_left_s < 0.0) {
        text += cat({" until you press ", next});
      } else if (std::isfinite(s.phase_left_s)) {
        text += cat({"  ", fixed(s.phase_left_s, 1), " s left"});
      }
      const int used = area.put(1, row, truncate(text, w - 1, g.ellipsis), Role::Normal);
      if (!slowed_shown && 1 + used + 2 + text_width(slowed) <= w) {
        area.put(1 + used + 2, row, slowed, Role::Warn);
        slowed_shown = true;
      }
      ++row;
    }
  }

  // The whole sequence's progress, by planned time.
  if (row < h) {
    const double p = std::isfinite(s.progress) ? std::clamp(s.progress, 0.0, 1.0) : 0.0;
    const std::string pct = cat({integer(static_cast<long long>(std::floor(p * 100.0))), "%"});
    const std::string tail = slowed_shown ? "" : (w >= 40 ? slowed : std::string("slowed"));
    int bar = w - 1 - 2 - 1 - text_width(pct) - (tail.empty() ? 0 : 2 + text_width(tail));
    bar = std::clamp(bar, 4, 40);
    const int filled = static_cast<int>(std::lround(p * bar));
    const char32_t full = info.ascii ? U'#' : U'█';
    const char32_t empty = info.ascii ? U'.' : U'░';
    area.put(1, row, "[", Role::Dim);
    for (int i = 0; i < bar; ++i) {
      area.put_char(2 + i, row, i < filled ? full : empty, i < filled ? Role::Ok : Role::Dim);
    }
    area.put(2 + bar, row, "]", Role::Dim);
    int col = 2 + bar + 2;
    col += area.put(col, row, pct, Role::Normal);
    if (!tail.empty()) area.put(col + 2, row, tail, Role::Warn);
    ++row;
  }

  const std::string keys = fitting(room, [&](bool brief) { return gate_keys_text(info, brief); });
  if (!keys.empty()) line(keys, Role::Dim);
  return row;
}

}  // namespace snake
