# servo_sim: the snake-servo-sim executable, simulated servos (sim/'s SimulatedServoChain) served
# on a pseudo-terminal in real time, for snake-console --port, the emulator tests and the bus
# benchmark.
add_executable(snake-servo-sim main.cpp pseudo_terminal.cpp servo_emulator.cpp)
target_compile_definitions(snake-servo-sim PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}"
                                                   SNAKE_DATA_FROM_BIN="${SNAKE_DATA_FROM_BIN}")
target_link_libraries(snake-servo-sim PRIVATE snake_config snake_sim snake_bus snake_model snake_core snake_build_info
                                              CLI11::CLI11 fmt::fmt snake_warnings)
set_target_properties(snake-servo-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
