// Game-controller mapping lines (SDL's database format) checked one by one, so a bad line is
// reported with its line number; SDL's own loader returns only a count and skips bad lines.
#pragma once

#include <string>
#include <string_view>

#include "snake/core/diagnostic.hpp"

namespace snake::gamepad_detail {

/// What to do with one line of a mapping database.
struct MappingLine {
  enum class Kind { Skip, Add, Error };
  Kind kind = Kind::Skip;
  std::string message;  ///< for Error
};

/// Checks one line (GUID,name,element:input,...): blank lines, `#` comments and lines for
/// another platform (platform:Windows ...) are skipped; a line without a platform field is taken,
/// as SDL_GAMECONTROLLERCONFIG takes it. Needs no SDL state (only SDL's name tables).
MappingLine check_mapping_line(std::string_view line, std::string_view platform);

/// Adds every good line of the file with SDL_GameControllerAddMapping (SDL's game-controller
/// subsystem must be running), and returns `path:line: error: ...` for each bad one (and for a
/// file that cannot be read).
Diagnostics load_controller_db(const std::string& path);

/// The lines of SDL_GAMECONTROLLERCONFIG (which SDL has loaded itself) checked the same way, so
/// a typo there is reported instead of silently ignored; adds nothing.
Diagnostics check_controller_config_env();

}  // namespace snake::gamepad_detail
