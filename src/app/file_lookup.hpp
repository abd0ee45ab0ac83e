// Where the files a run names are found: the path given, the current folder, the user's folder,
// the shipped files (config/file_search), and where the console saves gaits.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "snake/config/file_search.hpp"
#include "snake/config/gait_loader.hpp"

namespace snake::app {

class FileLookup {
 public:
  explicit FileLookup(SearchInputs inputs);
  /// The process's own: the environment, the binary's path and its compile-time folders.
  static FileLookup for_this_process();

  /// `path` as found (first in folders()), or unchanged when no folder has it, so that the
  /// loader's "cannot open" names what was asked.
  std::string locate(const std::string& path) const;
  /// --robot NAME|FILE and --keymap NAME|FILE: a bare name is robots/NAME.toml, keymaps/NAME.toml.
  std::string robot(const std::string& name_or_path) const;
  std::string keymap(const std::string& name_or_path) const;
  /// Where a located file came from (for --print-config), nothing when not found.
  std::optional<FoundFile> find(const std::string& path) const;

  /// The gait folders of a run, lowest precedence first: --gaits DIR alone when given, else the
  /// shipped gaits, the user's, then ./gaits (the same folder twice counts once).
  std::vector<GaitFolder> gait_folders(const std::optional<std::string>& given) const;
  /// Where the console saves a tuned gait or a taught sequence: --gaits DIR when given, else
  /// the user's gaits folder (created when saving), so that an installed console never writes
  /// into the shipped files and finds the saved file next time.
  std::string gait_save_folder(const std::optional<std::string>& given) const;

  const std::vector<SearchFolder>& folders() const { return folders_; }
  const std::string& user_dir() const { return user_dir_; }
  const SearchInputs& inputs() const { return inputs_; }

 private:
  SearchInputs inputs_;
  std::vector<SearchFolder> folders_;
  std::string user_dir_;
};

}  // namespace snake::app
