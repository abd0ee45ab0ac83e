# sim: simulated Dynamixel X-series servos at the level of their control table, several of them on
# one simulated wire (the server side of the bus), and SimBus, the dry run's ServoBus: the real
# Dynamixel code path over a loopback to them. Built from the servo-model table (model/); bus/
# knows nothing of it.
add_library(snake_sim simulated_servo.cpp servo_layout.cpp servo_physics.cpp servo_chain.cpp protocol1_chain.cpp sim_bus.cpp split_sim_bus.cpp
                      sim_world.cpp)
# snake_kinematics for the locomotion model of the dry run's body.
target_link_libraries(snake_sim PUBLIC snake_bus snake_model snake_core
                      PRIVATE snake_kinematics snake_warnings)
