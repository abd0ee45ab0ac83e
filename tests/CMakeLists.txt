# Tests mirror the modules: tests/<module>/*.tests.cpp build into one Catch2 executable per
# module, and each TEST_CASE becomes its own ctest entry.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(snake_catch_main STATIC catch_main.cpp)
target_link_libraries(snake_catch_main PUBLIC Catch2::Catch2)
# The test executables' own code at -O1 in a Release build: the code under test (the libraries)
# stays -O3, and the Catch-heavy test files compile a third faster (CI's time is limited). Every
# target linking snake_catch_main gets it, and so does the shared catch.hpp PCH, which must be
# built with the options of the targets that reuse it. The sanitizer build keeps its own level.
# At -O1 g++ 12 warns falsely on std::string concatenations (-Warray-bounds, -Wrestrict,
# -Wstringop-overflow: GCC bug 105329 and kin); the libraries keep those warnings.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT SNAKE_SANITIZE)
  set(SNAKE_TEST_OPTIMIZE -O1 -Wno-array-bounds -Wno-restrict -Wno-stringop-overflow)
endif()
target_compile_options(snake_catch_main PUBLIC ${SNAKE_TEST_OPTIMIZE})

# catch.hpp (17,000 lines) precompiled once and reused by every test executable: about 0.8 s of
# compile per test file saved, two minutes of CI. Built with the test files' warnings, so that the
# reuse matches their flags.
add_library(snake_catch_pch OBJECT catch_pch.cpp)
target_link_libraries(snake_catch_pch PRIVATE Catch2::Catch2 snake_warnings)
target_compile_options(snake_catch_pch PRIVATE ${SNAKE_TEST_OPTIMIZE})
target_precompile_headers(snake_catch_pch PRIVATE <catch2/catch.hpp>)

# Every test runs without the developer's own configuration: XDG_CONFIG_HOME names a folder that
# is never made, so no config.toml, gaits, keymaps or robots of the user's change what a test
# sees (a test that wants a user folder sets its own).
set(SNAKE_TEST_ENVIRONMENT "XDG_CONFIG_HOME=set:${PROJECT_BINARY_DIR}/tests/no-user-config")

# snake_isolate_tests(): the same for the tests add_test added in the calling folder (CMake 3.25
# sets test properties only in the folder that added them); each tests/*/CMakeLists.txt ends with it.
function(snake_isolate_tests)
  get_property(tests DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTY TESTS)
  if(tests)
    set_property(TEST ${tests} APPEND PROPERTY ENVIRONMENT_MODIFICATION "${SNAKE_TEST_ENVIRONMENT}")
  endif()
endfunction()

# snake_add_tests(<module> LIBS <targets...>): builds tests/<module>/*.tests.cpp.
function(snake_add_tests module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.tests.cpp)
  set(target ${module}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE snake_catch_main ${ARG_LIBS} snake_warnings)
  target_precompile_headers(${target} REUSE_FROM snake_catch_pch)
  target_compile_definitions(${target} PRIVATE SNAKE_SOURCE_DIR="${SNAKE_SOURCE_DIR}"
                                               SNAKE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # --warn NoTests: a ctest entry whose name does not select its test case (a name CMake cut at a
  # ";") fails instead of passing with nothing run.
  catch_discover_tests(${target} TEST_PREFIX "${module}: " EXTRA_ARGS --warn NoTests
                       PROPERTIES ENVIRONMENT_MODIFICATION "${SNAKE_TEST_ENVIRONMENT}")
endfunction()

snake_add_tests(model LIBS snake_model)
# gait: the shipped gaits are loaded through config, as the shipped-files tests do.
snake_add_tests(gait LIBS snake_gait snake_config)
# config: the saved-gait proof runs the control loop on simulated servos.
snake_add_tests(config LIBS snake_config snake_sim)
# control: the gamepad mapper drives the real loop in gamepad_loop.tests.cpp.
snake_add_tests(control LIBS snake_control snake_sim snake_input)
snake_add_tests(view LIBS snake_view)
# report: the page read back by a small XML reader of the tests' own.
snake_add_tests(report LIBS snake_report)
# kinematics: the shipped sequences are loaded through config.
snake_add_tests(kinematics LIBS snake_kinematics snake_config)
snake_add_tests(input LIBS snake_input)
# gamepad: SDL's virtual joysticks stand in for pads, so the tests drive SDL directly too.
find_package(SDL2 REQUIRED CONFIG)
snake_add_tests(gamepad LIBS snake_gamepad SDL2::SDL2)
snake_add_tests(bus LIBS snake_bus snake_sim)
snake_add_tests(sim LIBS snake_sim)
# replay: recordings are written by the real recorder and read back.
snake_add_tests(replay LIBS snake_replay snake_sim)
snake_add_tests(serial LIBS snake_serial)
# app: the headless run's ending on simulated servos; the app is an executable, so the sources
# under test are compiled in.
snake_add_tests(app LIBS snake_config snake_control snake_sim snake_bus snake_gait snake_model
                snake_core snake_tui snake_gamepad SDL2::SDL2 fmt::fmt)
target_sources(app_tests PRIVATE ${SNAKE_SOURCE_DIR}/src/app/headless_run.cpp
                                 ${SNAKE_SOURCE_DIR}/src/app/session.cpp
                                 ${SNAKE_SOURCE_DIR}/src/app/gamepad_link.cpp
                                 ${SNAKE_SOURCE_DIR}/src/app/user_settings.cpp)
target_include_directories(app_tests PRIVATE ${SNAKE_SOURCE_DIR}/src/app)
target_compile_definitions(app_tests PRIVATE SNAKE_VERSION="${PROJECT_VERSION}")
# The real serial path against snake-servo-sim on a pseudo-terminal.
snake_add_tests(emulator LIBS snake_serial snake_config)
add_dependencies(emulator_tests snake-servo-sim)
target_compile_definitions(emulator_tests PRIVATE SNAKE_SERVO_SIM="$<TARGET_FILE:snake-servo-sim>")
# A tick and a gait sample allocate nothing: a counting global allocator in its own executable.
add_subdirectory(alloc)
add_subdirectory(cli)
add_subdirectory(tui)
add_subdirectory(bench)
add_subdirectory(fuzz)
add_subdirectory(install)
