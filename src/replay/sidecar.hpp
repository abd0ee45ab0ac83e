// The sidecar JSON beside a recording: the few facts the replay and the report show.
#pragma once

#include <string>

#include "snake/replay/recording.hpp"

namespace snake {

/// Reads `<csv_path>.json` (sidecar_path()) into the recording's robot, version, start time and
/// flight reason. False with `error` empty when there is no sidecar; false with `error` set
/// ("FILE: ...") when it is not the JSON the recorder writes.
bool read_sidecar(const std::string& csv_path, Recording& recording, std::string& error);

/// The same from JSON text (`name` for messages).
bool parse_sidecar(const std::string& text, const std::string& name, Recording& recording,
                   std::string& error);

}  // namespace snake
