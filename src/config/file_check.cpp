// --check: tells a file's kind from its content and validates it with its loader.

#include "snake/config/file_check.hpp"

#include "snake/config/gait_loader.hpp"
#include "snake/config/keymap_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/config/script_loader.hpp"
#include "toml_reader.hpp"

namespace snake {

const char* file_kind_name(FileKind kind) {
  switch (kind) {
    case FileKind::Robot:
      return "robot profile";
    case FileKind::Gait:
      return "gait";
    case FileKind::Script:
      return "script";
    case FileKind::Keymap:
      return "keymap";
    case FileKind::Unknown:
      break;
  }
  return "unknown";
}

FileCheck check_file(const std::string& path, const GaitLibrary* gaits) {
  FileCheck out;
  auto text = config::read_text_file(path, out.diagnostics);
  if (!text) return out;
  auto doc = config::parse_toml(*text, path, out.diagnostics);
  if (!doc) return out;
  if (doc->contains("module")) {
    out.kind = FileKind::Robot;
    out.diagnostics = load_robot_text(*text, path).diagnostics;
  } else if (doc->contains("vertical") || doc->contains("lateral")) {
    out.kind = FileKind::Gait;
    out.diagnostics = load_gait_text(*text, path).diagnostics;
  } else if (doc->contains("step")) {
    out.kind = FileKind::Script;
    const Loaded<Script> script = load_script_text(*text, path);
    out.diagnostics = script.diagnostics;
    if (script.value && gaits != nullptr) {
      out.diagnostics = check_script_against(*script.value, *gaits, path);
    }
  } else if (doc->contains("bind")) {
    out.kind = FileKind::Keymap;
    out.diagnostics = load_keymap_text(*text, path).diagnostics;
  } else {
    out.diagnostics.push_back({path, 1, 1,
                               "cannot tell what kind of file this is: a robot profile has "
                               "[[module]] tables, a gait has [vertical] and [lateral] tables, a "
                               "script has [[step]] tables, a keymap has [[bind]] tables"});
  }
  return out;
}

}  // namespace snake
