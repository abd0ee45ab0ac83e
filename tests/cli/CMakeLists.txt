# The recording files as python's csv and json modules read them (flight records, sidecars, columns).
add_test(NAME "cli: recording files" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/recording.tests.sh $<TARGET_FILE:snake-console>)
add_test(NAME "cli: command line contract" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli.tests.sh $<TARGET_FILE:snake-console> ${SNAKE_SOURCE_DIR})
