// --check: tells a file's kind from its content, validates it with its loader and, for scripts
// and keymaps, against the run they would drive.

#include "snake/config/file_check.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "run_checks.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/keymap_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/config/script_loader.hpp"
#include "snake/config/terrain_loader.hpp"
#include "snake/config/user_config.hpp"
#include "snake/core/did_you_mean.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

/// What a sequence is checked for without a robot: the shipped snake16.
constexpr std::size_t kShippedModules = 16;

/// Whether a file with a `kind` key is a terrain file: its kind is "terrain", or a typo of it
/// (then the terrain loader says what is wrong) rather than of "sequence".
bool is_terrain_kind(const toml::table& doc) {
  const auto kind = doc["kind"].value_exact<std::string>();
  if (!kind) return false;
  return *kind == "terrain" || did_you_mean(*kind, {"sequence", "terrain"}) == "terrain";
}

/// A keymap's bindings against the run: a key acts on whatever gait is selected when it is
/// pressed, so gait.select must name a gait or sequence of the library, a parameter must be one
/// that some gait or sequence has and a gait.set value must lie within the widest range one
/// gives it; a servo id
/// must be the robot's (a servo action without one acts on the console's selected servo).
/// `doc` is the keymap's TOML, whose [[bind]] tables the bindings follow one to one.
Diagnostics check_keymap_against(const Keymap& keymap, const toml::table& doc,
                                 const RunTarget& target, const std::string& path) {
  Diagnostics out;
  const toml::array* binds = doc["bind"].as_array();
  if (binds == nullptr || binds->size() != keymap.bindings.size()) return out;

  std::vector<config::ParamFact> widest;
  std::vector<std::string> paths;
  if (target.gaits != nullptr) {
    // A sequence's own parameters ("stair_height_mm") are set by the same actions.
    std::vector<std::vector<config::ParamFact>> sources;
    for (const GaitSpec& g : target.gaits->gaits) sources.push_back(config::param_facts(g));
    for (const SequenceSpec& s : target.gaits->sequences) {
      std::vector<config::ParamFact> facts;
      for (const SequenceParam& p : s.params) facts.push_back({p.name, p.range});
      sources.push_back(std::move(facts));
    }
    for (const std::vector<config::ParamFact>& facts : sources) {
      for (const config::ParamFact& p : facts) {
        auto it = std::find_if(widest.begin(), widest.end(),
                               [&](const config::ParamFact& k) { return k.path == p.path; });
        if (it == widest.end()) {
          widest.push_back(p);
          paths.push_back(p.path);
        } else {
          it->range.min = std::min(it->range.min, p.range.min);
          it->range.max = std::max(it->range.max, p.range.max);
        }
      }
    }
  }

  for (std::size_t i = 0; i < keymap.bindings.size(); ++i) {
    const Command& c = keymap.bindings[i].command;
    const toml::table* t = (*binds)[i].as_table();
    if (t == nullptr) continue;
    // At the arguments, as the loader reports them (at the action when there are none).
    const toml::node* at = t->get("args") != nullptr ? t->get("args") : t->get("action");
    const config::Position pos = at != nullptr ? config::position_of(*at) : config::Position{};
    auto problem = [&](std::string message) {
      out.push_back({path, pos.line, pos.column, std::move(message)});
    };
    if (auto servo = config::servo_problem(c, target.robot, false)) problem(*servo);
    if (target.gaits == nullptr) continue;
    const std::string text(c.text_view());
    if (c.action == ActionId::GaitSelect && target.gaits->find(text) == nullptr &&
        target.gaits->find_sequence(text) == nullptr) {
      problem("no gait named '" + text + "' in the gait folder" +
              config::suggestion(text, target.gaits->names()));
    }
    if (c.action != ActionId::GaitSet && c.action != ActionId::GaitIncrease &&
        c.action != ActionId::GaitDecrease) {
      continue;
    }
    const auto known = std::find_if(widest.begin(), widest.end(),
                                    [&](const config::ParamFact& k) { return k.path == text; });
    if (known == widest.end()) {
      problem("no gait has a parameter '" + text + "'" + config::suggestion(text, paths));
    } else if (c.action == ActionId::GaitSet &&
               !(c.value >= known->range.min && c.value <= known->range.max)) {
      problem("'gait.set " + text + "' value " + config::format_number(c.value) + " is outside [" +
              config::format_number(known->range.min) + ", " +
              config::format_number(known->range.max) + "], the widest range a gait gives it");
    }
  }
  return out;
}

}  // namespace

Diagnostics check_sequence_against(const SequenceSpec& spec, const RunTarget& target,
                                   const std::string& path) {
  Diagnostics out;
  if (target.gaits != nullptr) {
    SequenceSpec resolved = spec;
    out = resolve_sequence_gaits(resolved, target.gaits->gaits);
    for (Diagnostic& d : out) d.path = path;  // the file checked, whatever spec.source_path says
    // Seam: the pre-flight of `resolved` on *target.robot (limits, speeds, statics) goes here.
  }
  return out;
}

namespace {

/// config.toml by its name, or a file of nothing but its keys (a copy under another name).
bool is_user_config(const std::string& path, const toml::table& doc) {
  if (std::filesystem::path(path).filename() == "config.toml") return true;
  static const std::set<std::string, std::less<>> keys = {
      "schema", "robot", "port", "baud", "keymap", "rate_hz", "recording_folder"};
  bool any = false;
  for (const auto& [key, node] : doc) {
    if (keys.find(key.str()) == keys.end()) return false;
    any = any || key.str() != "schema";
  }
  return any;
}

}  // namespace

const char* file_kind_name(FileKind kind) {
  switch (kind) {
    case FileKind::Robot:
      return "robot profile";
    case FileKind::Gait:
      return "gait";
    case FileKind::Sequence:
      return "sequence";
    case FileKind::Script:
      return "script";
    case FileKind::Keymap:
      return "keymap";
    case FileKind::Terrain:
      return "terrain";
    case FileKind::UserConfig:
      return "user configuration";
    case FileKind::Unknown:
      break;
  }
  return "unknown";
}

FileCheck check_file(const std::string& path, const RunTarget& target) {
  FileCheck out;
  auto text = config::read_text_file(path, out.diagnostics);
  if (!text) return out;
  auto doc = config::parse_toml(*text, path, out.diagnostics);
  if (!doc) return out;
  if (doc->contains("kind") && is_terrain_kind(*doc)) {
    out.kind = FileKind::Terrain;
    out.diagnostics = load_terrain_text(*text, path).diagnostics;
  } else if (doc->contains("kind")) {
    out.kind = FileKind::Sequence;
    const Loaded<SequenceSpec> sequence =
        target.robot != nullptr ? load_sequence_text(*text, path, target.robot->module_count(),
                                                     target.robot->even_module_axis)
                                : load_sequence_text(*text, path, kShippedModules, Axis::Vertical);
    out.diagnostics = sequence.diagnostics;
    if (sequence.value) {
      const Diagnostics against = check_sequence_against(*sequence.value, target, path);
      out.diagnostics.insert(out.diagnostics.end(), against.begin(), against.end());
    }
  } else if (doc->contains("module")) {
    out.kind = FileKind::Robot;
    out.diagnostics = load_robot_text(*text, path).diagnostics;
  } else if (doc->contains("vertical") || doc->contains("lateral")) {
    out.kind = FileKind::Gait;
    out.diagnostics = load_gait_text(*text, path).diagnostics;
  } else if (doc->contains("step")) {
    out.kind = FileKind::Script;
    const Loaded<Script> script = load_script_text(*text, path);
    out.diagnostics = script.diagnostics;
    if (script.value) {
      const Diagnostics against = check_script_against(*script.value, target, path);
      out.diagnostics.insert(out.diagnostics.end(), against.begin(), against.end());
    }
  } else if (doc->contains("bind")) {
    out.kind = FileKind::Keymap;
    const Loaded<Keymap> keymap = load_keymap_text(*text, path);
    out.diagnostics = keymap.diagnostics;
    if (keymap.value) {
      const Diagnostics against = check_keymap_against(*keymap.value, *doc, target, path);
      out.diagnostics.insert(out.diagnostics.end(), against.begin(), against.end());
    }
  } else if (is_user_config(path, *doc)) {
    out.kind = FileKind::UserConfig;
    out.diagnostics = load_user_config_text(*text, path).diagnostics;
  } else {
    out.diagnostics.push_back({path, 1, 1,
                               "cannot tell what kind of file this is: a sequence has "
                               "kind = \"sequence\", a terrain kind = \"terrain\", a robot "
                               "profile has "
                               "[[module]] tables, a gait has [vertical] and [lateral] tables, a "
                               "script has [[step]] tables, a keymap has [[bind]] tables, a user "
                               "configuration is named config.toml"});
  }
  return out;
}

}  // namespace snake
