# gamepad: game controllers and joysticks through SDL2 (joystick and game-controller subsystems
# only), polled on their own thread; the game-controller database loader. The only code that
# includes SDL.h.
find_package(SDL2 REQUIRED CONFIG)

add_library(snake_gamepad controller_db.cpp gamepad_service.cpp)
target_link_libraries(snake_gamepad PUBLIC snake_input snake_core PRIVATE SDL2::SDL2 fmt::fmt
                                                                          snake_warnings)
