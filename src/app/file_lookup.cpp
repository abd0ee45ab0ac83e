// Where the files a run names are found, and where the console saves gaits.
#include "file_lookup.hpp"

#include <filesystem>

namespace snake::app {

namespace fs = std::filesystem;

FileLookup::FileLookup(SearchInputs inputs)
    : inputs_(std::move(inputs)),
      folders_(search_folders(inputs_)),
      user_dir_(user_config_dir(inputs_)) {}

FileLookup FileLookup::for_this_process() {
  return FileLookup(current_search_inputs(SNAKE_DATA_FROM_BIN, SNAKE_SOURCE_DIR));
}

std::optional<FoundFile> FileLookup::find(const std::string& path) const {
  return find_file(folders_, path);
}

std::string FileLookup::locate(const std::string& path) const {
  const std::optional<FoundFile> found = find(path);
  return found ? found->path : path;
}

std::string FileLookup::robot(const std::string& name_or_path) const {
  return locate(named_file(name_or_path, "robots"));
}

std::string FileLookup::keymap(const std::string& name_or_path) const {
  return locate(named_file(name_or_path, "keymaps"));
}

std::vector<GaitFolder> FileLookup::gait_folders(const std::optional<std::string>& given) const {
  if (given) return {{*given, origin_word(FileOrigin::Given), true}};
  std::vector<GaitFolder> out;
  // folders_ runs from the highest precedence down; the library wants the lowest first.
  for (auto it = folders_.rbegin(); it != folders_.rend(); ++it) {
    const fs::path dir =
        it->origin == FileOrigin::Here ? fs::path("gaits") : fs::path(it->path) / "gaits";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    // Run from the source tree, ./gaits is the tree's gaits: read once, as "here".
    for (auto same = out.begin(); same != out.end(); ++same) {
      if (fs::equivalent(same->path, dir, ec)) {
        out.erase(same);
        break;
      }
    }
    out.push_back({dir.string(), origin_word(it->origin), false});
  }
  return out;
}

std::string FileLookup::gait_save_folder(const std::optional<std::string>& given) const {
  if (given) return *given;
  if (!user_dir_.empty()) return (fs::path(user_dir_) / "gaits").string();
  return "gaits";
}

}  // namespace snake::app
