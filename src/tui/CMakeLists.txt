# tui: the curses adapter (terminal.cpp, the only code that includes curses.h), the UI loops (console_app.cpp live, replay_console.cpp for a recording)
# and the key handling it feeds (key_handler.cpp, pure).
set(CURSES_NEED_NCURSES TRUE)
set(CURSES_NEED_WIDE TRUE)
find_package(Curses REQUIRED)
find_package(Threads REQUIRED)

add_library(snake_tui terminal.cpp console_app.cpp replay_console.cpp replay_session.cpp replay_keys.cpp key_handler.cpp gait_save_key.cpp teach_keys.cpp
                      teach_session.cpp external_input.cpp)
target_link_libraries(snake_tui PUBLIC snake_view snake_input snake_control snake_replay
                                PRIVATE ${CURSES_LIBRARIES} Threads::Threads snake_warnings)
target_include_directories(snake_tui PRIVATE ${CURSES_INCLUDE_DIRS})
target_compile_definitions(snake_tui PRIVATE _XOPEN_SOURCE_EXTENDED NCURSES_WIDECHAR=1)
