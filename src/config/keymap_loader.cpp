// Loads keymaps/*.toml into a Keymap, its [gamepad] part included, every problem reported at
// path:line:col.
#include "snake/config/keymap_loader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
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

/// Pieces appended one by one: `"'" + std::string(...)` trips a false -Wrestrict in g++ 12 (PR
/// 105329).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::string out;
  (out.append(std::string_view(parts)), ...);
  return out;
}

constexpr std::int64_t kMaxRawButton = 127;
constexpr std::int64_t kMaxRawAxis = 63;

std::vector<std::string> button_names() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < kPadButtons; ++i) {
    out.emplace_back(pad_button_name(static_cast<PadButton>(i)));
  }
  return out;
}

std::vector<std::string> axis_names() {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < kPadAxes; ++i)
    out.emplace_back(pad_axis_name(static_cast<PadAxis>(i)));
  return out;
}

/// What the pads print on their buttons and guides write, as SDL names them.
struct PadAlias {
  std::string_view alias, name;
};
constexpr std::array<PadAlias, 26> kPadAliases = {{
    {"lb", "leftshoulder"},  {"l1", "leftshoulder"}, {"rb", "rightshoulder"},
    {"r1", "rightshoulder"}, {"ls", "leftstick"},    {"l3", "leftstick"},
    {"rs", "rightstick"},    {"r3", "rightstick"},   {"select", "back"},
    {"share", "back"},       {"view", "back"},       {"options", "start"},
    {"menu", "start"},       {"home", "guide"},      {"ps", "guide"},
    {"cross", "a"},          {"circle", "b"},        {"square", "x"},
    {"triangle", "y"},       {"up", "dpup"},         {"down", "dpdown"},
    {"left", "dpleft"},      {"right", "dpright"},   {"lt", "lefttrigger"},
    {"l2", "lefttrigger"},   {"r2", "righttrigger"},
}};

/// The SDL name the operator probably meant: a pad's own label, or a name a typo away (only
/// for longer words: short ones are a typo away from everything).
std::optional<std::string> suggest_pad_name(std::string_view written,
                                            const std::vector<std::string>& names) {
  std::string lower(written);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  for (const PadAlias& a : kPadAliases) {
    if (a.alias == lower && std::find(names.begin(), names.end(), a.name) != names.end()) {
      return std::string(a.name);
    }
  }
  if (std::find(names.begin(), names.end(), lower) != names.end()) return lower;
  if (lower.size() < 3) return std::nullopt;
  return did_you_mean(lower, names);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out.append(out.empty() ? "" : ", ").append(n);
  return out;
}

const char* layer_name(PadLayer layer) {
  switch (layer) {
    case PadLayer::Base:
      return "the base layer";
    case PadLayer::Modifier:
      return "the modifier layer";
    case PadLayer::Both:
      break;
  }
  return "both layers";
}

bool layers_overlap(PadLayer a, PadLayer b) {
  return a == PadLayer::Both || b == PadLayer::Both || a == b;
}

/// The [gamepad] part of a keymap: the deadman and modifier buttons, [[gamepad.button]] and
/// [[gamepad.axis]] entries, every problem at its value.
class GamepadReader {
 public:
  GamepadReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  GamepadMapping read(const toml::table& t) {
    GamepadMapping mapping;
    mapping.present = true;
    TableReader r(t, "[gamepad]", path_, diags_);
    mapping.deadman = special(r, "deadman", true);
    mapping.modifier = special(r, "modifier", false);
    if (mapping.deadman && mapping.modifier && *mapping.deadman == *mapping.modifier) {
      r.error_at(*t.get("modifier"), "the modifier is the deadman's button: give it its own");
      mapping.modifier.reset();
    }
    deadman_ = mapping.deadman;
    modifier_ = mapping.modifier;
    has_modifier_ = t.contains("modifier");
    if (const toml::array* buttons = r.table_array("button", false)) {
      std::size_t i = 0;
      for (const toml::node& node : *buttons) read_button(*node.as_table(), ++i, mapping);
    }
    if (const toml::array* axes = r.table_array("axis", false)) {
      std::size_t i = 0;
      for (const toml::node& node : *axes) read_axis(*node.as_table(), ++i, mapping);
    }
    r.finish();
    return mapping;
  }

 private:
  struct Seen {
    PadInput input;
    PadLayer layer = PadLayer::Base;
    int line = 0;
  };

  /// `deadman` / `modifier`: a button's name, or a raw button's index.
  std::optional<PadInput> special(TableReader& r, std::string_view key, bool required) {
    r.allow(key);
    const toml::node* node = r.table_node().get(key);
    std::string where = "'";
    where.append(key).append("' in [gamepad]");
    if (node == nullptr) {
      if (required) {
        r.error("missing key " + where +
                " (the button that must be held for motion while the pad leads)");
      }
      return std::nullopt;
    }
    if (auto i = node->value_exact<std::int64_t>()) {
      if (*i < 0 || *i > kMaxRawButton) {
        r.error_at(*node, where + " is " + std::to_string(*i) + ": a raw button index is 0.." +
                              std::to_string(kMaxRawButton));
        return std::nullopt;
      }
      return PadInput{PadInput::Kind::RawButton, static_cast<int>(*i)};
    }
    if (auto name = node->value_exact<std::string>()) return named_button(r, *node, where, *name);
    r.error_at(*node, where + " must be a button's name or a raw button index");
    return std::nullopt;
  }

  std::optional<PadInput> named_button(TableReader& r, const toml::node& node,
                                       const std::string& where, const std::string& name) {
    if (auto b = pad_button_named(name)) {
      return PadInput{PadInput::Kind::Button, static_cast<int>(*b)};
    }
    std::string message = where + " is '" + name + "': ";
    if (pad_axis_named(name)) {
      message += "an axis, not a button (bind axes in [[gamepad.axis]])";
    } else {
      message += "not a button";
      if (auto s = suggest_pad_name(name, button_names())) {
        message += " (did you mean '" + *s + "'?)";
      }
      message += "; buttons are " + joined(button_names());
    }
    r.error_at(node, std::move(message));
    return std::nullopt;
  }

  std::optional<PadInput> named_axis(TableReader& r, const toml::node& node,
                                     const std::string& where, const std::string& name) {
    if (auto a = pad_axis_named(name)) return PadInput{PadInput::Kind::Axis, static_cast<int>(*a)};
    std::string message = where + " is '" + name + "': ";
    if (pad_button_named(name)) {
      message += "a button, not an axis (bind buttons in [[gamepad.button]])";
    } else {
      message += "not an axis";
      if (auto s = suggest_pad_name(name, axis_names())) message += " (did you mean '" + *s + "'?)";
      message += "; axes are " + joined(axis_names());
    }
    r.error_at(node, std::move(message));
    return std::nullopt;
  }

  /// `name_key` (an SDL name) or `raw_key` (an index): exactly one of them.
  std::optional<PadInput> input(TableReader& r, bool axis, const toml::node** at) {
    const std::string_view name_key = axis ? "axis" : "button";
    const std::string_view raw_key = axis ? "raw_axis" : "raw_button";
    const auto name = r.string(name_key, false);
    const auto raw = r.integer(raw_key, false, 0, axis ? kMaxRawAxis : kMaxRawButton);
    const toml::node* name_node = r.table_node().get(name_key);
    const toml::node* raw_node = r.table_node().get(raw_key);
    *at = name_node != nullptr ? name_node : raw_node;
    if (name_node != nullptr && raw_node != nullptr) {
      r.error_at(*raw_node,
                 cat("give '", name_key, "' or '", raw_key, "' in ", r.context(), ", not both"));
      return std::nullopt;
    }
    if (name_node == nullptr && raw_node == nullptr) {
      r.error(cat("missing key '", name_key, "' (or '", raw_key, "') in ", r.context()));
      return std::nullopt;
    }
    const std::string where = cat("'", name_key, "' in ", r.context());
    if (name)
      return axis ? named_axis(r, *name_node, where, *name)
                  : named_button(r, *name_node, where, *name);
    if (raw) {
      return PadInput{axis ? PadInput::Kind::RawAxis : PadInput::Kind::RawButton,
                      static_cast<int>(*raw)};
    }
    return std::nullopt;
  }

  std::optional<PadLayer> layer(TableReader& r) {
    const auto written = r.choice("layer", false, {"base", "modifier", "both"});
    if (!written)
      return r.table_node().contains("layer") ? std::nullopt : std::optional(PadLayer::Base);
    if (*written == "modifier" && !has_modifier_) {
      r.error_at(
          *r.table_node().get("layer"),
          "'layer' in " + r.context() + " is 'modifier' but [gamepad] has no 'modifier' button");
      return std::nullopt;
    }
    return *written == "base"       ? PadLayer::Base
           : *written == "modifier" ? PadLayer::Modifier
                                    : PadLayer::Both;
  }

  static std::string shown(const PadInput& in) {
    switch (in.kind) {
      case PadInput::Kind::Button:
        return cat("button '", pad_button_name(static_cast<PadButton>(in.index)), "'");
      case PadInput::Kind::Axis:
        return cat("axis '", pad_axis_name(static_cast<PadAxis>(in.index)), "'");
      case PadInput::Kind::RawButton:
        return "raw button " + std::to_string(in.index);
      case PadInput::Kind::RawAxis:
        break;
    }
    return "raw axis " + std::to_string(in.index);
  }

  /// An input bound twice in one layer is an error at the second binding.
  bool unique(TableReader& r, const toml::node& at, std::vector<Seen>& seen, const PadInput& in,
              PadLayer l) {
    const int line = config::position_of(at).line;
    for (const Seen& s : seen) {
      if (!(s.input == in) || !layers_overlap(s.layer, l)) continue;
      r.error_at(at, shown(in) + " is already bound in " +
                         layer_name(s.layer == PadLayer::Both ? l : s.layer) + " at line " +
                         std::to_string(s.line));
      return false;
    }
    seen.push_back({in, l, line});
    return true;
  }

  bool not_special(TableReader& r, const toml::node& at, const PadInput& in) {
    const char* role = deadman_ && *deadman_ == in     ? "the deadman"
                       : modifier_ && *modifier_ == in ? "the modifier"
                                                       : nullptr;
    if (role == nullptr) return true;
    r.error_at(at, shown(in) + " is " + role + " in [gamepad]: it cannot also act");
    return false;
  }

  void read_button(const toml::table& t, std::size_t index, GamepadMapping& mapping) {
    TableReader r(t, "[[gamepad.button]] #" + std::to_string(index), path_, diags_);
    const toml::node* at = nullptr;
    const std::optional<PadInput> in = input(r, false, &at);
    const std::optional<config::CommandRead> command = config::read_command(r);
    std::optional<PadLayer> l = layer(r);
    r.finish();
    if (!in || !command || !l) return;
    // The stop acts in every layer, whatever the entry says: a held modifier never hides it.
    if (command->command.action == ActionId::MotionEstop) l = PadLayer::Both;
    if (!not_special(r, *at, *in) || !unique(r, *at, buttons_seen_, *in, *l)) return;
    PadButtonBinding b;
    b.input = *in;
    b.layer = *l;
    b.command = command->command;
    b.action_text = command->text;
    b.line = config::position_of(*at).line;
    mapping.buttons.push_back(std::move(b));
  }

  void read_axis(const toml::table& t, std::size_t index, GamepadMapping& mapping) {
    TableReader r(t, "[[gamepad.axis]] #" + std::to_string(index), path_, diags_);
    const toml::node* at = nullptr;
    const std::optional<PadInput> in = input(r, true, &at);
    const auto control = r.choice("control", true, {"speed", "steer", "param"});
    PadAxisBinding b;
    bool ok = true;
    const auto number = [&](std::string_view key, double min, double max, double& to) {
      if (!r.table_node().contains(key)) {
        r.allow(key);
        return;
      }
      if (auto v = r.number(key, false, min, max)) {
        to = *v;
      } else {
        ok = false;
      }
    };
    number("deadzone", 0.0, 0.9, b.deadzone);
    number("scale", 0.0, 10.0, b.scale);
    number("expo", 0.0, 1.0, b.expo);
    if (ok && b.scale <= 0.0) {
      r.error_at(*t.get("scale"), "'scale' in " + r.context() + " is 0: the axis would do nothing");
      ok = false;
    }
    if (r.table_node().contains("invert")) {
      if (auto v = r.boolean("invert", false))
        b.invert = *v;
      else
        ok = false;
    } else {
      r.allow("invert");
    }
    std::optional<PadLayer> l = layer(r);
    r.finish();
    if (!in || !control || !l || !ok) return;
    if (!unique(r, *at, axes_seen_, *in, *l)) return;
    b.input = *in;
    b.layer = *l;
    b.control = *control == "speed"   ? AxisControl::Speed
                : *control == "steer" ? AxisControl::Steer
                                      : AxisControl::Param;
    b.line = config::position_of(*at).line;
    mapping.axes.push_back(b);
  }

  const std::string& path_;
  Diagnostics& diags_;
  std::optional<PadInput> deadman_, modifier_;
  bool has_modifier_ = false;
  std::vector<Seen> buttons_seen_, axes_seen_;
};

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
    if (const toml::table* pad = r.table("gamepad", false)) read_gamepad(*pad, keymap.gamepad);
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

  void read_gamepad(const toml::table& t, GamepadMapping& mapping) {
    GamepadReader pad(path_, diags_);
    mapping = pad.read(t);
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
