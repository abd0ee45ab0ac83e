# Benchmarks: built with everything, run by scripts/bench (numbers go in the README). ctest only
# checks that each one runs; it never asserts on time.
add_executable(gait_frame_bench gait_frame_bench.cpp)
target_link_libraries(gait_frame_bench PRIVATE snake_gait snake_warnings)
add_test(NAME "bench: gait frame benchmark runs" COMMAND gait_frame_bench 10 all 16 64)

# The real serial path's cycle rate against snake-servo-sim, compared with the wire limit of the
# bytes it moves: the vendor-SDK-style loop (126..146, two writes) against ours (compact feedback,
# one write per cycle) and compact feedback alone; with --buses, one bus of 16 against two buses
# of 16 in parallel. ctest runs each 0.2 s at 1 Mbps.
add_executable(bus_cycle_bench bus_cycle_bench.cpp)
target_link_libraries(bus_cycle_bench PRIVATE snake_serial snake_config snake_warnings)
target_compile_definitions(bus_cycle_bench PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}"
                                                   SNAKE_SERVO_SIM="$<TARGET_FILE:snake-servo-sim>")
add_dependencies(bus_cycle_bench snake-servo-sim)
add_test(NAME "bench: bus cycle benchmark runs" COMMAND bus_cycle_bench 0.2 1000000)
# Two buses of 16 (robots/snake32.toml, a MultiBus, one emulator per bus) against one bus of 16.
add_test(NAME "bench: two-bus cycle benchmark runs" COMMAND bus_cycle_bench --buses 0.2 1000000)

# The control rate held in real time: snake-console --headless --record against snake-servo-sim
# (sidewinding, --rate 1000 at 4 Mbps by default); ticks, overruns and freshness from the
# recording. ctest runs 0.5 s at 100 Hz and 1 Mbps.
add_executable(bus_rate_bench bus_rate_bench.cpp)
target_link_libraries(bus_rate_bench PRIVATE snake_config snake_warnings)
target_compile_definitions(bus_rate_bench PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}"
                                                  SNAKE_SERVO_SIM="$<TARGET_FILE:snake-servo-sim>"
                                                  SNAKE_CONSOLE="$<TARGET_FILE:snake-console>")
add_dependencies(bus_rate_bench snake-servo-sim snake-console)
add_test(NAME "bench: bus rate benchmark runs" COMMAND bus_rate_bench 0.5 100@1000000)
set_tests_properties("bench: bus rate benchmark runs" PROPERTIES TIMEOUT 120)

# One control tick (SimBus and an in-bench null bus; callgrind instructions via scripts/bench),
# and run()'s achieved rate and jitter in real time against SimBus.
add_executable(control_tick_bench control_tick_bench.cpp)
target_link_libraries(control_tick_bench PRIVATE snake_control snake_sim snake_config snake_warnings)
target_compile_definitions(control_tick_bench PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}")
# Exported symbols, so that CONTROL_TICK_BENCH_TRACE's call stacks have names.
set_target_properties(control_tick_bench PROPERTIES ENABLE_EXPORTS ON)
add_test(NAME "bench: control tick benchmark runs" COMMAND control_tick_bench 50 0.05 16 64)

# The console screen's render cost (pure views, no curses).
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE snake_view snake_warnings)
target_compile_definitions(render_bench PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}")
add_test(NAME "bench: render benchmark runs" COMMAND render_bench 3)

# Stop latency end to end: snake-console on a pseudo-terminal of its own against snake-servo-sim;
# from the stop key written to its terminal to the first frozen SYNC_WRITE the emulator receives.
# Real time, about 1.5 s per trial: scripts/bench runs 30 per rate; ctest only runs 3 trials.
find_package(Threads REQUIRED)
add_executable(stop_latency_bench stop_latency_bench.cpp)
target_link_libraries(stop_latency_bench PRIVATE snake_warnings Threads::Threads)
target_compile_definitions(stop_latency_bench PRIVATE SNAKE_SERVO_SIM="$<TARGET_FILE:snake-servo-sim>"
                                                      SNAKE_CONSOLE="$<TARGET_FILE:snake-console>")
add_dependencies(stop_latency_bench snake-servo-sim snake-console)
add_test(NAME "bench: stop latency benchmark runs" COMMAND stop_latency_bench 3 100@1000000)
set_tests_properties("bench: stop latency benchmark runs" PROPERTIES TIMEOUT 120)

# The dry run's locomotion model: nanoseconds and instructions (scripts/bench, --callgrind) per
# step on sidewinding, and the real-time factor at 50 Hz.
add_executable(locomotion_bench locomotion_bench.cpp)
target_link_libraries(locomotion_bench PRIVATE snake_kinematics snake_config snake_gait snake_warnings)
target_compile_definitions(locomotion_bench PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}")
add_test(NAME "bench: locomotion benchmark runs" COMMAND locomotion_bench 50 16 64)

# A replay's costs: reading a recording, its memory per row, the rebuild after a jump.
add_executable(replay_bench replay_bench.cpp)
target_link_libraries(replay_bench PRIVATE snake_tui snake_warnings)
add_test(NAME "bench: replay benchmark runs" COMMAND replay_bench 5)

snake_isolate_tests()
