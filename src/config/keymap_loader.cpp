// Loads keymaps/*.toml into a Keymap, every problem reported at path:line:col.
#include "snake/config/keymap_loader.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include "command_reader.hpp"
#include "snake/core/did_you_mean.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

using config::TableReader;

constexpr std::string_view kKeyList =
    "keys are single characters, space, enter, tab, esc, backspace, delete, insert, home, end, "
    "pgup, pgdn, up, down, left, right, f1..f12, ctrl+LETTER";

/// What the operator probably meant by a chord that is none: "ctrl-x" and "^x" for "ctrl+x",
/// or a named key a typo away.
std::optional<std::string> suggest_chord(const std::string& written) {
  for (std::string_view prefix : {"ctrl-", "ctrl_", "c-", "^"}) {
    if (written.size() != prefix.size() + 1) continue;
    std::string head = written.substr(0, prefix.size());
    std::transform(head.begin(), head.end(), head.begin(), [](char c) {
      return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    });
    if (head != prefix) continue;
    if (auto chord = normalise_chord("ctrl+" + written.substr(prefix.size()))) return chord;
  }
  if (written.size() < 2) return std::nullopt;
  std::string lower = written;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  // The named keys normalise_chord accepts (checked before suggesting one).
  const std::vector<std::string> names = {
      "space", "enter", "tab", "esc",  "backspace", "delete", "insert", "home", "end",
      "pgup",  "pgdn",  "up",  "down", "left",      "right",  "f1",     "f2",   "f3",
      "f4",    "f5",    "f6",  "f7",   "f8",        "f9",     "f10",    "f11",  "f12"};
  // Short names are a typo away from each other ("f1", "up"): only suggest for longer words.
  if (lower.size() < 4) return std::nullopt;
  auto suggestion = did_you_mean(lower, names);
  if (suggestion && !normalise_chord(*suggestion)) return std::nullopt;
  return suggestion;
}

class KeymapReader {
 public:
  KeymapReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  std::optional<Keymap> read(const toml::table& doc) {
    Keymap keymap;
    keymap.source_path = path_;
    TableReader r(doc, "the top level", path_, diags_);
    r.integer("schema", true, 1, 1);
    if (auto v = r.string("name", true)) keymap.name = *v;
    if (auto v = r.string("description", false)) keymap.description = *v;
    const toml::array* binds = r.table_array("bind", true);
    if (binds != nullptr) {
      std::size_t i = 0;
      for (const toml::node& node : *binds) read_bind(*node.as_table(), ++i, keymap);
    }
    r.finish();

    // Without any [[bind]] the missing key says it all.
    if (binds != nullptr) {
      require_bound(r, ActionId::MotionEstop, " (the stop)");
      require_bound(r, ActionId::AppQuit, "");
    }
    if (!diags_.empty()) return std::nullopt;
    return keymap;
  }

 private:
  void read_bind(const toml::table& t, std::size_t index, Keymap& keymap) {
    TableReader r(t, "[[bind]] #" + std::to_string(index), path_, diags_);
    Binding binding;

    std::optional<std::string> chord;
    if (auto written = r.string("key", true)) {
      const toml::node& node = *t.get("key");
      chord = normalise_chord(*written);
      if (!chord) {
        std::string message = "'key' is '" + *written + "': not a key";
        if (auto s = suggest_chord(*written)) message += " (did you mean '" + *s + "'?)";
        message.append("; ").append(kKeyList);
        r.error_at(node, std::move(message));
      } else {
        check_unique(r, node, *written, *chord);
      }
    }

    // An action named counts as bound even when its key or arguments are wrong: that mistake has
    // its own message already.
    if (auto action = t.get("action")) {
      if (auto name = action->value_exact<std::string>()) named_.push_back(*name);
    }
    const std::optional<config::CommandRead> command = config::read_command(r);
    const auto mode = r.choice("mode", false, {"toggle", "hold"});
    r.finish();
    if (!chord || !command) return;

    binding.chord = *chord;
    binding.command = command->command;
    binding.action_text = command->text;
    binding.line = config::position_of(*t.get("key")).line;
    if (mode == "hold") {
      binding.mode = BindingMode::Hold;
      binding.command.held = true;
    }
    keymap.bindings.push_back(std::move(binding));
  }

  /// A chord bound twice is an error at the second one, whatever else is wrong with either.
  void check_unique(TableReader& r, const toml::node& node, const std::string& written,
                    const std::string& chord) {
    const int line = config::position_of(node).line;
    const auto seen = std::find_if(chords_.begin(), chords_.end(),
                                   [&](const SeenChord& s) { return s.chord == chord; });
    if (seen == chords_.end()) {
      chords_.push_back({chord, line});
      return;
    }
    std::string shown = "'" + written + "'";
    if (written != chord) shown += " (" + chord + ")";
    r.error_at(node, "key " + shown + " is already bound at line " + std::to_string(seen->line));
  }

  void require_bound(TableReader& r, ActionId action, std::string_view why) {
    const std::string_view name = action_info(action).name;
    if (std::find(named_.begin(), named_.end(), name) != named_.end()) return;
    std::string message = "keymap binds no key to ";
    message.append(name).append(why);
    if (const toml::node* n = r.table_node().get("name")) {
      r.error_at(*n, std::move(message));
    } else {
      diags_.push_back({path_, 1, 1, std::move(message)});
    }
  }

  struct SeenChord {
    std::string chord;
    int line = 0;
  };

  const std::string& path_;
  Diagnostics& diags_;
  std::vector<SeenChord> chords_;
  std::vector<std::string> named_;  ///< every `action` written, valid or not
};

}  // namespace

Loaded<Keymap> load_keymap_text(std::string_view text, const std::string& path) {
  return config::load_text_with<Keymap, KeymapReader>(text, path);
}

Loaded<Keymap> load_keymap_file(const std::string& path) {
  return config::load_file_with<Keymap>(path, load_keymap_text);
}

}  // namespace snake
