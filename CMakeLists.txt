cmake_minimum_required(VERSION 3.25)
project(snake_console VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SNAKE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# CI sets CI=true: there every warning is an error, so a warning never lands on main.
if("$ENV{CI}" STREQUAL "true")
  set(SNAKE_WERROR_DEFAULT ON)
else()
  set(SNAKE_WERROR_DEFAULT OFF)
endif()
option(SNAKE_WERROR "Treat warnings as errors" ${SNAKE_WERROR_DEFAULT})

# One interface target carries the project's warning flags to every module.
add_library(snake_warnings INTERFACE)
target_compile_options(snake_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(SNAKE_WERROR)
  target_compile_options(snake_warnings INTERFACE -Werror)
endif()

if(SNAKE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where an installed snake-console finds its shipped gaits, keymaps and robots: share/snake-console
# beside bin/, found from the executable's own path (so an install into any prefix, or a .deb
# unpacked anywhere, works). A binary run from its build tree has no such folder and falls back to
# the source tree it was built from (SNAKE_SOURCE_DIR).
include(GNUInstallDirs)
set(SNAKE_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/snake-console")
file(RELATIVE_PATH SNAKE_DATA_FROM_BIN "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${SNAKE_DATA_INSTALL_DIR}")
set(SNAKE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

find_package(tomlplusplus 3.3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# Modules, in dependency order: each depends only on those above it.
add_subdirectory(src/core)
add_subdirectory(src/model)
add_subdirectory(src/gait)
add_subdirectory(src/bus)
add_subdirectory(src/kinematics)
add_subdirectory(src/sim)
add_subdirectory(src/serial)
add_subdirectory(src/control)
add_subdirectory(src/replay)
add_subdirectory(src/report)
add_subdirectory(src/input)
add_subdirectory(src/gamepad)
add_subdirectory(src/config)
add_subdirectory(src/view)
add_subdirectory(src/tui)
add_subdirectory(src/servo_sim)
add_subdirectory(src/app)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
