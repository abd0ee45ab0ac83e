// What every run shares: the recorder set-up and the opening commands.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "snake/control/control_loop.hpp"
#include "snake/control/recorder.hpp"
#include "snake/control/recording_metadata.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

/// Where a run's flight-recorder files go: beside the recording when there is one (the folder
/// its path names, "." for a bare file name: where the operator asked for files), else
/// `$XDG_STATE_HOME/snake-console` when XDG_STATE_HOME is an absolute path (the XDG rule: a
/// relative one is ignored), else `$HOME/.local/state/snake-console` (HOME absolute too); empty
/// when neither is usable. Never the current folder by default. Pure: the environment is passed
/// in (null = unset).
std::string flight_folder(const std::optional<std::string>& record, const char* xdg_state_home,
                          const char* home);

/// What the recordings' sidecar JSON says about the run, as far as the command line knows it:
/// `argv`, the robot (name and absolute file), the gait selected at start (none: empty) and the
/// program's version. attach_recorder() adds the gait files and the start time.
RecordingMetadata run_metadata(const std::vector<std::string>& argv, const RobotModel& robot,
                               const std::optional<std::string>& selected_gait);

/// Opens the recorder of a run (the CSV at `path` if given, and always the flight recorder, its
/// files in flight_folder() of the environment: beside `path` unless that is a device or a FIFO,
/// else the state folder, created with its parents, mode 0700, at the first flight record; its
/// nearest existing parent must be writable now) and attaches it to
/// `loop`. `metadata` gets the gait files and the start time. `world`: the bus models where the
/// body goes (the dry run), so the recording has its columns. Null, with the reason printed,
/// when it cannot.
std::unique_ptr<Recorder> attach_recorder(ControlLoop& loop, std::size_t modules,
                                          const std::optional<std::string>& path,
                                          RecordingMetadata metadata = {}, bool world = false);

/// What a run does first: preselect the gait, say the robot is on its side, then the script.
std::vector<TimedCommand> opening_commands(const std::optional<std::string>& gait,
                                           Orientation orientation,
                                           const std::vector<TimedCommand>& script);

Command simple_command(ActionId id, std::string_view text = {});

// --- replay to the robot (issue 14) ---
/// The motion sources a run has beyond the gait folder's (--play-recording's replay), after the
/// teach-in slot in the loop's order. `make` builds a fresh set for one loop (empty function:
/// none); `descriptions` has one line per source it makes, for the console's picker.
struct MoreSources {
  std::function<std::vector<std::unique_ptr<MotionSource>>()> make;
  std::vector<std::string> descriptions;
  std::vector<std::unique_ptr<MotionSource>> build() const {
    return make ? make() : std::vector<std::unique_ptr<MotionSource>>{};
  }
};

}  // namespace snake::app
