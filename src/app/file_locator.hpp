// Where shipped files are found: the path given, the current folder, then the source tree.
#pragma once

#include <string>

namespace snake::app {

/// Finds a shipped file: `path` as given (relative to the current directory) when it exists,
/// else the same relative path inside the source tree the binary was built from, so the
/// commands work from any folder. Returns `path` unchanged when neither exists.
std::string locate(const std::string& path);

}  // namespace snake::app
