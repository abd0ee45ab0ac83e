# control: what turns operator intent into safe goals: the action vocabulary, the limiter, the
# supervisor and control loop (tick() takes time as an argument), and the session recorder.
add_library(snake_control limiter.cpp actions.cpp control_loop.cpp recorder.cpp tick_record.cpp)
target_link_libraries(snake_control PUBLIC snake_bus snake_gait snake_model PRIVATE snake_warnings)
# The recorder's writer thread.
find_package(Threads REQUIRED)
target_link_libraries(snake_control PRIVATE Threads::Threads)
