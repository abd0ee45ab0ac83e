# Fuzzing the Protocol 2.0 packet parser (tests/fuzz/fuzz_status_parser.cpp).
#
# fuzz_status_parser_smoke is built with any compiler and runs the libFuzzer entry point over 20000
# deterministic inputs mutated from the reference test vectors (ctest: "fuzz: status parser
# smoke"). Given file names it replays them instead, e.g. a crash file found by libFuzzer.
#
# The real libFuzzer target, fuzz_status_parser, is built only by clang. From the repository root:
#
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#         -DCMAKE_CXX_COMPILER=clang++-14
#   cmake --build build-fuzz --target fuzz_status_parser fuzz_status_parser_smoke
#   mkdir -p build-fuzz/corpus
#   build-fuzz/tests/fuzz/fuzz_status_parser_smoke --write-seeds build-fuzz/corpus
#   build-fuzz/tests/fuzz/fuzz_status_parser -max_total_time=600 -max_len=4096 build-fuzz/corpus
#
# (add -jobs=N -workers=N to use N cores). libFuzzer grows the corpus directory as it finds new
# paths, and a failure leaves crash-<sha1> in the current directory; replay it with
#   build-fuzz/tests/fuzz/fuzz_status_parser crash-<sha1>
# or under g++ with build/tests/fuzz/fuzz_status_parser_smoke crash-<sha1>.

add_executable(fuzz_status_parser_smoke fuzz_status_parser.cpp fuzz_smoke_main.cpp)
target_link_libraries(fuzz_status_parser_smoke PRIVATE snake_bus snake_warnings)
add_test(NAME "fuzz: status parser smoke" COMMAND fuzz_status_parser_smoke)

# The recording reader the same way: fuzz_recording_smoke (ctest: "fuzz: recording reader smoke")
# and, under clang, the libFuzzer target fuzz_recording
# (build-fuzz/tests/fuzz/fuzz_recording -max_total_time=600 build-fuzz/corpus-csv).
add_executable(fuzz_recording_smoke fuzz_recording.cpp fuzz_recording_smoke.cpp)
target_link_libraries(fuzz_recording_smoke PRIVATE snake_replay snake_warnings)
add_test(NAME "fuzz: recording reader smoke" COMMAND fuzz_recording_smoke)

if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # The codec sources are compiled into the fuzzer itself: coverage feedback needs them
  # instrumented, and snake_bus stays uninstrumented for everything else in this build. Only the
  # pure codec is needed, so the rest of snake_bus (and its dependencies) stays out.
  set(bus_sources ${PROJECT_SOURCE_DIR}/src/bus/protocol.cpp
                  ${PROJECT_SOURCE_DIR}/src/bus/status_parser.cpp)
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                 -fno-omit-frame-pointer)
  add_executable(fuzz_status_parser fuzz_status_parser.cpp ${bus_sources})
  target_include_directories(fuzz_status_parser PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(fuzz_status_parser PRIVATE ${fuzz_flags})
  target_link_options(fuzz_status_parser PRIVATE ${fuzz_flags})
  target_link_libraries(fuzz_status_parser PRIVATE snake_warnings)
  add_executable(fuzz_recording fuzz_recording.cpp)
  target_compile_options(fuzz_recording PRIVATE ${fuzz_flags})
  target_link_options(fuzz_recording PRIVATE ${fuzz_flags})
  target_link_libraries(fuzz_recording PRIVATE snake_replay snake_warnings)
endif()

snake_isolate_tests()
