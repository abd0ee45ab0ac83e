# kinematics: forward kinematics of the chain, the body shape, the statics of a pose, the sine
# fit of trajectories and the dry run's locomotion model (the only user of Eigen).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(snake_kinematics backbone.cpp statics.cpp sine_fit.cpp locomotion.cpp
                             locomotion_solvers.cpp)
# Eigen3::Eigen is an imported target, so its headers come in as -isystem and its own
# -Wconversion warnings stay out of the build.
# snake_gait for GaitSpec, the sine fit's output.
target_link_libraries(snake_kinematics PUBLIC snake_model snake_gait PRIVATE Eigen3::Eigen snake_warnings)
