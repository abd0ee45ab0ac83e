# kinematics: forward kinematics of the chain and the body shape (the only user of Eigen).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(snake_kinematics backbone.cpp)
# Eigen3::Eigen is an imported target, so its headers come in as -isystem and its own
# -Wconversion warnings stay out of the build.
target_link_libraries(snake_kinematics PUBLIC snake_model PRIVATE Eigen3::Eigen snake_warnings)
