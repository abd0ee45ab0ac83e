// Where shipped files are found: the path given, the current folder, then the source tree.
#include "file_locator.hpp"

#include <filesystem>

namespace snake::app {

std::string locate(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec)) return path;
  const fs::path p(path);
  if (p.is_relative()) {
    const fs::path in_tree = fs::path(SNAKE_SOURCE_DIR) / p;
    if (fs::exists(in_tree, ec)) return in_tree.string();
  }
  return path;
}

}  // namespace snake::app
