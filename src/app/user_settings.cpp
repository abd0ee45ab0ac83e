// The user's config.toml merged under the command line, and where each value came from.
#include "user_settings.hpp"

#include <fmt/core.h>

#include <filesystem>

namespace snake::app {

namespace {

template <class T>
std::string where(const UserConfig& config, const ConfigValue<T>& v) {
  return fmt::format("{}:{}:{}", config.path, v.line, v.column);
}

std::string toml_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out.append(", ");
    out.append(toml_string(items[i]));
  }
  out.append("]");
  return out;
}

/// Why a run takes no port from config.toml, or nullptr when it does.
const char* port_unused_because(const Options& o) {
  if (o.dry_run) return "--dry-run";
  if (o.fast) return "--fast (a dry run)";
  if (o.terrain) return "--terrain (a dry run)";
  if (o.sim_no_locomotion) return "--sim-no-locomotion (a dry run)";
  if (o.evaluate) return "--evaluate (the dry run's model)";
  if (o.replay) return "--replay (nothing is sent to servos)";
  if (o.report) return "--report";
  if (o.fit) return "--fit";
  if (!o.check.empty()) return "--check";
  return nullptr;
}

}  // namespace

std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(c);
    } else if (u < 0x20 || u == 0x7f) {
      out.append(fmt::format("\\u{:04X}", u));
    } else {
      out.push_back(c);
    }
  }
  out.push_back('"');
  return out;
}

std::string expand_home(const std::string& path, const std::string& home) {
  if (path == "~") return home;
  if (path.rfind("~/", 0) == 0 && !home.empty()) return home + path.substr(1);
  return path;
}

std::string auto_recording_path(const std::string& folder, const std::string& label,
                                const std::string& timestamp) {
  namespace fs = std::filesystem;
  const std::string stem = timestamp + (label.empty() ? std::string() : "-" + label);
  std::error_code ec;
  fs::path candidate = fs::path(folder) / (stem + ".csv");
  for (int n = 2; fs::exists(candidate, ec) && n < 1000; ++n) {
    candidate = fs::path(folder) / fmt::format("{}-{}.csv", stem, n);
  }
  return candidate.string();
}

std::vector<SettingRow> merge_user_config(Options& o, const UserConfig& config,
                                          const std::set<std::string>& given,
                                          const std::string& default_recording_folder) {
  // One setting: the command line's when it gave `flag`; else config.toml's, put in place by
  // `use`; else the default already in `o`.
  const auto setting = [&](const char* key, const char* flag, const auto& value, auto use) {
    SettingRow row{key, "", "default", ""};
    if (given.count(flag) != 0) {
      row.source = "command line";
    } else if (value) {
      row.source = where(config, *value);
      use(value->value);
    }
    return row;
  };
  std::vector<SettingRow> rows;

  SettingRow& robot = rows.emplace_back(
      setting("robot", "--robot", config.robot, [&](const std::string& v) { o.robot = v; }));
  robot.value = toml_string(o.robot);

  std::string unused;  // why config.toml's port is not taken, when it is not
  SettingRow& port = rows.emplace_back(
      setting("port", "--port", config.ports, [&](const std::vector<std::string>& v) {
        if (const char* why = port_unused_because(o)) {
          unused = fmt::format("{} not used: {}", toml_list(v), why);
          return;
        }
        o.ports = v;
        o.port = o.ports.front();
      }));
  port.note = unused;
  port.value = o.ports.empty() ? std::string() : toml_list(o.ports);
  if (o.ports.empty() && port.note.empty()) port.note = "none: a dry run on simulated servos";

  SettingRow& baud =
      rows.emplace_back(setting("baud", "--baud", config.baud, [&](int v) { o.baud = v; }));
  baud.value = o.baud ? std::to_string(*o.baud) : std::string();
  if (!o.baud) baud.note = "the robot profile's";

  SettingRow& keymap = rows.emplace_back(
      setting("keymap", "--keymap", config.keymap, [&](const std::string& v) { o.keymap = v; }));
  keymap.value = toml_string(o.keymap);

  SettingRow& rate = rows.emplace_back(
      setting("rate_hz", "--rate", config.rate_hz, [&](double v) { o.rate_hz = v; }));
  rate.value = fmt::format("{}", o.rate_hz);

  // No flag sets the folder itself: a bare --record uses it.
  o.recording_folder = default_recording_folder;
  SettingRow& folder =
      rows.emplace_back(setting("recording_folder", "", config.recording_folder,
                                [&](const std::string& v) { o.recording_folder = v; }));
  folder.note = "where --record without a file writes";
  folder.value = o.recording_folder.empty() ? std::string() : toml_string(o.recording_folder);
  return rows;
}

std::string config_report(const std::vector<SettingRow>& rows, const std::string& config_path,
                          const std::vector<SearchFolder>& folders) {
  std::string out =
      fmt::format("# snake-console's settings: the command line, then {}, then the defaults\n",
                  config_path.empty() ? std::string("no config.toml") : config_path);
  std::size_t key_w = 0;
  std::size_t value_w = 0;
  for (const SettingRow& r : rows) {
    key_w = std::max(key_w, r.key.size());
    value_w = std::max(value_w, r.value.size());
  }
  for (const SettingRow& r : rows) {
    const std::string comment = r.note.empty() ? r.source : fmt::format("{}; {}", r.source, r.note);
    // An unset value is shown commented out, so that the text stays a valid config.toml.
    const std::string line = r.value.empty()
                                 ? fmt::format("# {:<{}} = (unset)", r.key, key_w)
                                 : fmt::format("{:<{}} = {:<{}}", r.key, key_w, r.value, value_w);
    out.append(fmt::format("{}  # {}\n", line, comment));
  }
  out.append("# files (robots/, keymaps/, gaits/) are looked up in, first found wins:\n");
  for (const SearchFolder& f : folders) {
    out.append(fmt::format("#   {:<8} {}\n", origin_word(f.origin), f.path));
  }
  return out;
}

}  // namespace snake::app
