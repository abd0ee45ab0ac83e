# replay: recordings read back (the recorder's CSV in every layout it has written, its sidecar),
# the snapshot the console shows at a row, the replay's position and moves, and a recording as a
# motion source for the robot. Pure: reads files, no terminal, no threads.
add_library(snake_replay recording.cpp sidecar.cpp replay_snapshot.cpp replay_player.cpp
                         replay_motion.cpp)
target_link_libraries(snake_replay PUBLIC snake_control snake_core PRIVATE snake_warnings)
