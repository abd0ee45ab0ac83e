# gait: parametric gaits as pure math (no I/O, no clock).
add_library(snake_gait gait_spec.cpp gait_params.cpp gait_sampler.cpp preflight.cpp
                      wave_phase.cpp edit_rate.cpp expression.cpp
                      sequence_mode.cpp sequence_plan.cpp sequence_player.cpp sequence_gates.cpp
                      sequence_preflight.cpp)
target_link_libraries(snake_gait PUBLIC snake_model PRIVATE snake_warnings)
