# Allocation assertions: their own executable, because counting_allocator.cpp replaces the global
# operator new and delete of every program it is linked into.
add_executable(alloc_tests counting_allocator.cpp alloc.tests.cpp gait_alloc.tests.cpp
                           recorder_alloc.tests.cpp sequence_alloc.tests.cpp
                           locomotion_alloc.tests.cpp multi_bus_alloc.tests.cpp
                           history_alloc.tests.cpp replay_alloc.tests.cpp)
# The shared Catch main is compiled without the project's -Werror: under the sanitizers GCC 12
# warns (falsely) inside Catch's own regex code.
target_link_libraries(alloc_tests PRIVATE snake_catch_main snake_control snake_replay snake_sim snake_config snake_gait
                                          snake_kinematics snake_view snake_warnings)
target_compile_definitions(alloc_tests PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}")
target_precompile_headers(alloc_tests REUSE_FROM snake_catch_pch)
catch_discover_tests(alloc_tests TEST_PREFIX "alloc: " EXTRA_ARGS --warn NoTests)

snake_isolate_tests()
