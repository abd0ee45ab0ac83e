# config: TOML files -> model and gait structs, with file:line:col diagnostics.
# The only module that uses toml++.
add_library(snake_config toml_reader.cpp robot_loader.cpp bus_reader.cpp gait_loader.cpp
                         file_check.cpp
                         script_loader.cpp command_reader.cpp keymap_loader.cpp
                         gait_writer.cpp gait_save.cpp
                         sequence_loader.cpp angle_reader.cpp sequence_writer.cpp
                         terrain_loader.cpp file_search.cpp user_config_loader.cpp)
target_link_libraries(snake_config PUBLIC snake_model snake_gait snake_control snake_input
                                   PRIVATE tomlplusplus::tomlplusplus snake_warnings)
