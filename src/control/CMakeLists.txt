# control: what turns operator intent into safe goals: the limiter (and, next, the supervisor and
# the control loop). Pure logic: time comes in as arguments.
add_library(snake_control limiter.cpp)
target_link_libraries(snake_control PUBLIC snake_model PRIVATE snake_warnings)
