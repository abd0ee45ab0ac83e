// Where relative files are looked up: the current folder, the user's folder, the shipped files.
#include "snake/config/file_search.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>

namespace snake {

namespace fs = std::filesystem;

const char* origin_word(FileOrigin origin) {
  switch (origin) {
    case FileOrigin::Given:
      return "given";
    case FileOrigin::Here:
      return "here";
    case FileOrigin::User:
      return "user";
    case FileOrigin::Shipped:
      return "shipped";
    case FileOrigin::SourceTree:
      return "source";
  }
  return "?";
}

SearchInputs current_search_inputs(const std::string& data_from_bin,
                                   const std::string& source_dir) {
  SearchInputs in;
  if (const char* v = std::getenv("XDG_CONFIG_HOME")) in.xdg_config_home = v;
  if (const char* v = std::getenv("HOME")) in.home = v;
  // /proc/self/exe rather than argv[0]: the binary is usually found through PATH.
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n > 0) in.executable.assign(buf.data(), static_cast<std::size_t>(n));
  in.data_from_bin = data_from_bin;
  in.source_dir = source_dir;
  return in;
}

std::string user_config_dir(const SearchInputs& in) {
  // The specification: a relative $XDG_CONFIG_HOME is invalid and is ignored.
  if (!in.xdg_config_home.empty() && fs::path(in.xdg_config_home).is_absolute()) {
    return (fs::path(in.xdg_config_home) / "snake-console").string();
  }
  if (!in.home.empty()) return (fs::path(in.home) / ".config" / "snake-console").string();
  return {};
}

namespace {

bool is_folder(const std::string& path) {
  std::error_code ec;
  return !path.empty() && fs::is_directory(path, ec);
}

}  // namespace

std::vector<SearchFolder> search_folders(const SearchInputs& in) {
  std::vector<SearchFolder> folders{{".", FileOrigin::Here}};
  if (const std::string user = user_config_dir(in); is_folder(user)) {
    folders.push_back({user, FileOrigin::User});
  }
  std::string shipped;
  if (!in.executable.empty() && !in.data_from_bin.empty()) {
    shipped =
        (fs::path(in.executable).parent_path() / in.data_from_bin).lexically_normal().string();
    while (shipped.size() > 1 && shipped.back() == '/') shipped.pop_back();
  }
  if (is_folder(shipped)) {
    folders.push_back({shipped, FileOrigin::Shipped});
  } else if (is_folder(in.source_dir)) {
    // Only without an installed share folder: an installed binary never reads the tree it was
    // built from, even when that tree is still around.
    folders.push_back({in.source_dir, FileOrigin::SourceTree});
  }
  return folders;
}

std::optional<FoundFile> find_file(const std::vector<SearchFolder>& folders,
                                   const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (p.is_absolute()) {
    if (fs::exists(p, ec)) return FoundFile{path, FileOrigin::Given};
    return std::nullopt;
  }
  for (const SearchFolder& f : folders) {
    if (f.origin == FileOrigin::Here) {
      if (fs::exists(p, ec)) return FoundFile{path, FileOrigin::Here};
      continue;
    }
    const fs::path candidate = fs::path(f.path) / p;
    if (fs::exists(candidate, ec)) return FoundFile{candidate.string(), f.origin};
  }
  return std::nullopt;
}

std::string named_file(const std::string& name_or_path, const std::string& kind) {
  const bool is_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() >= 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".toml") == 0);
  if (is_path || name_or_path.empty()) return name_or_path;
  return kind + "/" + name_or_path + ".toml";
}

std::vector<ListedFile> list_files(const std::vector<SearchFolder>& folders,
                                   const std::string& kind) {
  std::map<std::string, ListedFile> by_name;
  for (const SearchFolder& f : folders) {
    const fs::path dir = f.origin == FileOrigin::Here ? fs::path(kind) : fs::path(f.path) / kind;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (!entry.is_regular_file(ec) || entry.path().extension() != ".toml") continue;
      // The earlier folder's file wins, as find_file would pick it.
      by_name.emplace(entry.path().stem().string(),
                      ListedFile{entry.path().stem().string(), entry.path().string(), f.origin});
    }
  }
  std::vector<ListedFile> out;
  out.reserve(by_name.size());
  for (auto& [name, file] : by_name) out.push_back(std::move(file));
  return out;
}

}  // namespace snake
