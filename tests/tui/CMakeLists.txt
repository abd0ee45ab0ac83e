add_test(NAME "tui: console end to end in tmux" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tui.tests.sh $<TARGET_FILE:snake-console>)
set_tests_properties("tui: console end to end in tmux" PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
