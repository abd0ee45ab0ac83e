// The run's settings settled before anything loads: config.toml, the files located, and the
// commands that report them.
#include "settings_command.hpp"

#include <fmt/core.h>

#include <ctime>
#include <filesystem>

#include "reports.hpp"
#include "session.hpp"
#include "snake/config/user_config.hpp"
#include "user_settings.hpp"

namespace snake::app {

namespace fs = std::filesystem;

namespace {

constexpr int kUsageError = 2;

void print_listed(const std::vector<ListedFile>& files, const char* what) {
  if (files.empty()) {
    fmt::print(stderr, "snake-console: no {} found\n", what);
    return;
  }
  std::size_t width = 0;
  for (const ListedFile& f : files) width = std::max(width, f.name.size());
  for (const ListedFile& f : files) {
    fmt::print("{:<{}}  {:<7}  {}\n", f.name, width, origin_word(f.origin), f.path);
  }
}

/// "robots/snake16.toml" -> its file, or an error naming what exists.
bool locate_named(std::string& value, const char* kind, const char* flag,
                  const FileLookup& lookup) {
  const std::string wanted = named_file(value, kind);
  if (const auto found = lookup.find(wanted)) {
    value = found->path;
    return true;
  }
  fmt::print(stderr, "snake-console: error: {} '{}': no such file ({} not found in", flag, value,
             wanted);
  for (const SearchFolder& f : lookup.folders()) fmt::print(stderr, " {}", f.path);
  fmt::print(stderr, ")");
  const std::vector<ListedFile> known = list_files(lookup.folders(), kind);
  if (!known.empty()) {
    fmt::print(stderr, "; known:");
    for (const ListedFile& f : known) fmt::print(stderr, " {}", f.name);
  }
  fmt::print(stderr, "\n");
  return false;
}

std::string note_for(const std::optional<FoundFile>& found) {
  if (!found) return "not found";
  return fmt::format("{} ({})", found->path, origin_word(found->origin));
}

}  // namespace

int settle_options(Options& o, const std::set<std::string>& given, const FileLookup& lookup) {
  std::string config_path;
  if (o.config_file) {
    config_path = *o.config_file;
  } else if (!o.no_config && !lookup.user_dir().empty()) {
    config_path = (fs::path(lookup.user_dir()) / "config.toml").string();
  }
  UserConfig config;
  if (!config_path.empty()) {
    Loaded<UserConfig> loaded = load_user_config_file(config_path);
    if (!loaded.ok()) {
      print_diagnostics(loaded.diagnostics);
      fmt::print(stderr, "snake-console: error: {} has errors (fix it, or run with --no-config)\n",
                 config_path);
      return kUsageError;
    }
    config = std::move(*loaded.value);
  }
  const std::string home = lookup.inputs().home;
  const std::string state = flight_folder(std::nullopt, std::getenv("XDG_STATE_HOME"),
                                          home.empty() ? nullptr : home.c_str());
  std::vector<SettingRow> rows = merge_user_config(
      o, config, given, state.empty() ? std::string() : (fs::path(state) / "recordings").string());
  o.recording_folder = expand_home(o.recording_folder, home);

  if (o.list_keymaps) {
    print_listed(list_files(lookup.folders(), "keymaps"), "keymaps");
    return 0;
  }
  if (o.list_robots) {
    print_listed(list_files(lookup.folders(), "robots"), "robot profiles");
    return 0;
  }
  if (o.print_config) {
    for (SettingRow& r : rows) {
      if (r.key == "robot") r.note = note_for(lookup.find(named_file(o.robot, "robots")));
      if (r.key == "keymap") r.note = note_for(lookup.find(named_file(o.keymap, "keymaps")));
    }
    fmt::print("{}", config_report(rows, config.path, lookup.folders()));
    return 0;
  }
  // What the run reads decides which files must exist now: --list-ports needs no robot, a
  // headless run no keymap.
  const bool lists_only = o.list_ports || o.list_joysticks || o.list_actions || o.report;
  const bool opens_console = !o.headless && !lists_only && o.check.empty() && !o.list_gaits &&
                             !o.describe_gait && !o.evaluate && !o.fit;
  if (lists_only) {
    o.robot = lookup.robot(o.robot);
  } else if (!locate_named(o.robot, "robots", "--robot", lookup)) {
    return kUsageError;
  }
  if (!opens_console) {
    o.keymap = lookup.keymap(o.keymap);
  } else if (!locate_named(o.keymap, "keymaps", "--keymap", lookup)) {
    return kUsageError;
  }
  return -1;
}

std::optional<std::string> new_recording_path(const std::string& folder, const std::string& label) {
  if (folder.empty()) {
    fmt::print(stderr,
               "snake-console: error: --record without a file needs a recording folder: set "
               "recording_folder in config.toml, or XDG_STATE_HOME or HOME\n");
    return std::nullopt;
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder, ec)) {
    fmt::print(stderr, "snake-console: error: cannot make the recording folder {}: {}\n", folder,
               ec.message());
    return std::nullopt;
  }
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  return auto_recording_path(folder, label, stamp);
}

}  // namespace snake::app
