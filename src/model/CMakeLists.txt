# model: the robot profile as an immutable struct; knows nothing of files.
add_library(snake_model robot_model.cpp servo_model.cpp)
target_link_libraries(snake_model PUBLIC snake_core PRIVATE snake_warnings)
