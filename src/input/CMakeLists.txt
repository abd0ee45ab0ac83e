# input: key chords -> actions (the Keymap); pure data, so no curses and no SDL here.
add_library(snake_input keymap.cpp)
target_link_libraries(snake_input PUBLIC snake_control PRIVATE snake_warnings)
