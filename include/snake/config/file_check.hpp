#pragma once

#include <string>

#include "snake/core/diagnostic.hpp"

namespace snake {

enum class FileKind { Robot, Gait, Script, Keymap, Unknown };

const char* file_kind_name(FileKind kind);

struct FileCheck {
  FileKind kind = FileKind::Unknown;
  Diagnostics diagnostics;
};

/// Validates any of the console's files, telling its kind from its content (a robot profile has
/// [[module]] tables, a gait [vertical]/[lateral] tables, a script [[step]] tables, a keymap
/// [[bind]] tables).
FileCheck check_file(const std::string& path);

}  // namespace snake
