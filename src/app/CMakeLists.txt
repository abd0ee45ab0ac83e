# app: the snake-console executable; command line (CLI11) and wiring, nothing else.
add_executable(snake-console main.cpp bus_factory.cpp command_line.cpp file_lookup.cpp user_settings.cpp settings_command.cpp session.cpp headless_run.cpp
                             console_run.cpp reports.cpp gamepad_link.cpp sequence_report.cpp
                             fit_command.cpp evaluate_command.cpp report_command.cpp
                             replay_command.cpp play_recording.cpp)
target_compile_definitions(snake-console PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}"
                                                 SNAKE_DATA_FROM_BIN="${SNAKE_DATA_FROM_BIN}"
                                                 SNAKE_VERSION="${PROJECT_VERSION}")
target_link_libraries(snake-console PRIVATE snake_report snake_tui snake_replay snake_gamepad snake_config snake_control snake_serial snake_sim snake_bus
                                            snake_gait snake_kinematics snake_model snake_core snake_build_info
                                            CLI11::CLI11 fmt::fmt snake_warnings)
set_target_properties(snake-console PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
