# input: key chords -> actions (the Keymap), terminal key events (the kitty keyboard protocol),
# the two-press guard, the terminal's drawing capabilities, gamepad mappings and their names;
# the gamepad mapper (pad samples -> commands); pure, so no curses and no SDL here.
add_library(snake_input keymap.cpp kitty_keys.cpp press_guard.cpp terminal_caps.cpp gamepad.cpp
                        gamepad_mapper.cpp)
target_link_libraries(snake_input PUBLIC snake_control PRIVATE snake_warnings)
