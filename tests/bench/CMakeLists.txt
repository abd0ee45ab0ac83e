# Benchmarks: built with everything, run by scripts/bench (numbers go in the README). ctest only
# checks that each one runs; it never asserts on time.
add_executable(gait_frame_bench gait_frame_bench.cpp)
target_link_libraries(gait_frame_bench PRIVATE snake_gait snake_warnings)
add_test(NAME "bench: gait frame benchmark runs" COMMAND gait_frame_bench 10 all 16 64)
