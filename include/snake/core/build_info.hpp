#pragma once

#include <string_view>

namespace snake {

/// The project's version (CMake's PROJECT_VERSION), e.g. "0.1.0".
std::string_view build_version();
/// What `git describe --always --dirty` said of the source tree at build time ("6c327dd1a2b3",
/// "6c327dd1a2b3-dirty" with uncommitted changes), "unknown" when built outside git.
/// Defined in a file generated at build time (library snake_build_info).
std::string_view source_revision();

}  // namespace snake
