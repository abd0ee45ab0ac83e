# The key handling, without a terminal: key events in, commands and screen state out.
add_executable(tui_tests key_handler.tests.cpp teach.tests.cpp replay.tests.cpp plot_keys.tests.cpp
                         replay_confirm.tests.cpp)
target_link_libraries(tui_tests PRIVATE snake_catch_main snake_tui snake_sim snake_kinematics snake_warnings)
target_compile_definitions(tui_tests PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}")
target_precompile_headers(tui_tests REUSE_FROM snake_catch_pch)
catch_discover_tests(tui_tests TEST_PREFIX "tui:" EXTRA_ARGS --warn NoTests)

add_test(NAME "tmux: the console end to end" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tui.tests.sh $<TARGET_FILE:snake-console>)
set_tests_properties("tmux: the console end to end" PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
add_test(NAME "tmux: replay end to end" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay.tests.sh $<TARGET_FILE:snake-console> ${SNAKE_SOURCE_DIR})
set_tests_properties("tmux: replay end to end" PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

snake_isolate_tests()
