#pragma once

// A sequence file the sequence tests share (for a robot of six modules): the loader's tests
// edit it into bad ones, the writer's load it and write it back. Line numbers matter.

#include <string>

namespace snake::testing {

inline const std::string kSequence = R"(kind = "sequence"
name = "steps"
description = "a test sequence"
transition_s = 1.5

[params.height_mm]
value = 80.0
min = 40.0
max = 120.0
step = 5.0

[segments]
head = [0, 1]
base = [3, 5]

[[phase]]
name = "approach"
gait = "wave"
cycles = 2.0

[[phase]]
name = "lift head"
interpolation = "linear"
wait = true
  [[phase.keyframe]]
  name = "start"
  move_s = 1.0
  angles = [0, 0, 0, 0, 0, 0]
  [[phase.keyframe]]
  name = "raise"
  move_s = 1.5
  hold_s = 0.5
  base = "base"
  [phase.keyframe.pose]
  head = { vertical = "30 + height_mm / 10", lateral = 0 }
  m2 = -20
)";

/// A gait the sequence's gait phase can name.
inline const std::string kWaveGait = R"(schema = 1
name = "wave"
description = "a test gait"

[vertical]
offset_deg = 0.0
amplitude_deg = 30.0
spatial_freq_deg = 45.0
temporal_freq_deg_s = 180.0
phase_deg = 0.0

[lateral]
offset_deg = 0.0
amplitude_deg = 30.0
spatial_freq_deg = 45.0
temporal_freq_deg_s = 180.0
phase_deg = 45.0
)";

}  // namespace snake::testing
