#pragma once

#include <optional>
#include <string>
#include <vector>

namespace snake {

/// Which folder a file was found in, as --list-gaits, --print-config and the gait picker say it.
enum class FileOrigin {
  Given,       ///< the path as given (an absolute path, or --gaits DIR)
  Here,        ///< the current folder
  User,        ///< $XDG_CONFIG_HOME/snake-console: the user's own gaits, keymaps, robots
  Shipped,     ///< the installed share/snake-console folder
  SourceTree,  ///< a binary run from its build tree: the source tree it was built from
};
/// "given", "here", "user", "shipped", "source".
const char* origin_word(FileOrigin origin);

/// One folder relative paths are looked up in.
struct SearchFolder {
  std::string path;  ///< "." for the current folder
  FileOrigin origin = FileOrigin::Here;
};

/// What the lookup depends on, read from the process once (current_search_inputs) so that the
/// lookup itself is a function of plain values.
struct SearchInputs {
  std::string xdg_config_home;  ///< $XDG_CONFIG_HOME, "" when unset
  std::string home;             ///< $HOME, "" when unset
  std::string executable;       ///< the running binary's absolute path ("" when unknown)
  std::string data_from_bin;    ///< the share folder relative to the binary's folder
  std::string source_dir;       ///< the source tree the binary was built from
};
/// The environment, /proc/self/exe, and the two compile-time paths given.
SearchInputs current_search_inputs(const std::string& data_from_bin, const std::string& source_dir);

/// $XDG_CONFIG_HOME/snake-console, or ~/.config/snake-console when XDG_CONFIG_HOME is unset or
/// not absolute (as the XDG base directory specification says); "" when neither is known.
std::string user_config_dir(const SearchInputs& in);

/// The folders a relative path is looked up in, first match wins: the current folder, the
/// user's folder, then the installed share folder (beside the binary) when it exists, else the
/// source tree (a binary run from its build tree). Folders that do not exist are left out,
/// except the current folder.
std::vector<SearchFolder> search_folders(const SearchInputs& in);

/// A file found by find_file.
struct FoundFile {
  std::string path;
  FileOrigin origin = FileOrigin::Given;
};

/// `path` as given when it is absolute or exists from the current folder; else the first of
/// `folders` holding it. Nothing when no folder has it.
std::optional<FoundFile> find_file(const std::vector<SearchFolder>& folders,
                                   const std::string& path);

/// A bare name stands for a shipped file: "snake16" with kind "robots" is "robots/snake16.toml".
/// Anything with a '/' or ending in ".toml" is a path and returned unchanged.
std::string named_file(const std::string& name_or_path, const std::string& kind);

/// One file of a kind ("keymaps", "robots", "robots/terrains", "gaits"), as listed for the
/// operator and the shell's completion.
struct ListedFile {
  std::string name;  ///< the file's stem: what --keymap NAME takes
  std::string path;
  FileOrigin origin = FileOrigin::Here;
};
/// Every *.toml directly in `kind` of each folder, sorted by name; a name found in an earlier
/// folder hides the later ones' (as find_file would pick it).
std::vector<ListedFile> list_files(const std::vector<SearchFolder>& folders,
                                   const std::string& kind);

}  // namespace snake
