# The recording files as python's csv and json modules read them (flight records, sidecars, columns).
add_test(NAME "cli: recording files" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/recording.tests.sh $<TARGET_FILE:snake-console>)
add_test(NAME "cli: command line contract" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli.tests.sh $<TARGET_FILE:snake-console> ${SNAKE_SOURCE_DIR})
# A tuned gait saved as the console's gait.save saves it replays the tuned run (issue 9).
add_executable(gait_save_driver gait_save_driver.cpp)
target_link_libraries(gait_save_driver PRIVATE snake_config snake_warnings)
add_test(NAME "cli: a saved tuned gait replays the tuned run"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gait_save.tests.sh $<TARGET_FILE:snake-console>
                 $<TARGET_FILE:gait_save_driver> ${SNAKE_SOURCE_DIR})
# Keyframe sequences on the command line: list, describe, check, --set, the stair climb through
# its gates, --fit (issue 11).
add_test(NAME "cli: keyframe sequences" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sequence.tests.sh $<TARGET_FILE:snake-console> ${SNAKE_SOURCE_DIR})
# The dry run's body on the ground: --evaluate, terrain files, the heat knobs, the recording's
# world columns (issue 12).
add_test(NAME "cli: locomotion and --evaluate" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/locomotion.tests.sh $<TARGET_FILE:snake-console> ${SNAKE_SOURCE_DIR})
# Robots over several buses (snake32 on two emulators, one unplugged) and Protocol 1.0 servos
# (issue 13).
add_test(NAME "cli: several buses and Protocol 1.0"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/buses.tests.sh $<TARGET_FILE:snake-console> ${SNAKE_SOURCE_DIR})
# A recorded dry run with a fault as an HTML run report: the fault on its timeline, usage errors
# (issue 14).
add_test(NAME "cli: run report" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report.tests.sh $<TARGET_FILE:snake-console>)
# Replay to the robot: a recorded dry run played again with --play-recording, its goals tracked;
# recordings that cannot be played refused (issue 14).
add_test(NAME "cli: a recorded run played on the robot"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/play_recording.tests.sh $<TARGET_FILE:snake-console>)
# The user's config.toml under the command line, its diagnostics, --print-config, the user's own
# gaits over the shipped ones, robots and keymaps by name, a bare --record (issue 15).
add_test(NAME "cli: user configuration and file lookup"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/settings.tests.sh $<TARGET_FILE:snake-console> ${SNAKE_SOURCE_DIR})

snake_isolate_tests()
