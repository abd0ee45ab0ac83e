# control: what turns operator intent into safe goals: the action vocabulary, the motion-source
# seam and the gait as a source, setpoints, the limiter, the supervisor, the pure update
# (ControlCore), the loop around it (read -> update -> write), its fixed-rate runner, and the
# session recorder.
add_library(snake_control
  actions.cpp
  control_core.cpp
  control_loop.cpp
  event_buffer.cpp
  gait_motion.cpp
  holding_start.cpp
  limiter.cpp
  loop_runner.cpp
  operator_commands.cpp
  sequence_commands.cpp
  sequence_motion.cpp
  recorder.cpp
  recording_metadata.cpp
  servo_actions.cpp
  setpoints.cpp
  supervisor.cpp
  telemetry.cpp
  tick_record.cpp)
target_link_libraries(snake_control PUBLIC snake_bus snake_gait snake_model snake_core
  PRIVATE snake_warnings)
# The recorder's writer thread; the loop's wake-up.
find_package(Threads REQUIRED)
target_link_libraries(snake_control PUBLIC Threads::Threads)
