// A fresh temporary folder for one test, removed with everything in it: tests write only there.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace snake::test {

class TempDir {
 public:
  /// A new folder under the system's temp dir, named `prefix` plus a unique suffix (mkdtemp).
  explicit TempDir(std::string_view prefix = "snake-test") {
    std::string pattern =
        (std::filesystem::temp_directory_path() / (std::string(prefix) + "-XXXXXX")).string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp " + pattern);
    path = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// `name` inside the folder.
  std::string file(std::string_view name) const { return (path / name).string(); }

  std::filesystem::path path;
};

}  // namespace snake::test
