#pragma once

#include <cstddef>
#include <string>

#include "snake/config/gait_loader.hpp"
#include "snake/core/diagnostic.hpp"

namespace snake {

/// The largest file any loader or --check reads: 1 MiB, far beyond any robot profile, gait,
/// script or keymap. Only regular files are read at all (never a device, a FIFO or a folder).
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;

enum class FileKind { Robot, Gait, Script, Keymap, Unknown };

const char* file_kind_name(FileKind kind);

struct FileCheck {
  FileKind kind = FileKind::Unknown;
  Diagnostics diagnostics;
};

/// Validates any of the console's files, telling its kind from its content (a robot profile has
/// [[module]] tables, a gait [vertical]/[lateral] tables, a script [[step]] tables, a keymap
/// [[bind]] tables). With `gaits`, a script is also checked against that library
/// (check_script_against: gait names, parameter paths, gait.set values).
FileCheck check_file(const std::string& path, const GaitLibrary* gaits = nullptr);

}  // namespace snake
