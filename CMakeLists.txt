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

# --- Installing, and the .deb (issue 15) ----------------------------------------------------------
# `cmake --install build --prefix P`: the binaries in P/bin, the shipped files in
# P/share/snake-console (where the binary finds them, SNAKE_DATA_FROM_BIN), the man pages, bash
# completion and the udev rule for the servo adapters. `scripts/package` makes the .deb.
install(TARGETS snake-console snake-servo-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY gaits keymaps robots DESTINATION ${SNAKE_DATA_INSTALL_DIR}
        FILES_MATCHING PATTERN "*.toml")
# CMAKE_INSTALL_DOCDIR would name the folder after the CMake project (snake_console).
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/snake-console)

# The man pages are written from each binary's --help (dist/man/man_page.cmake), so their OPTIONS
# are the binary's; a few milliseconds per page. Part of the default build only: a build of
# named targets (the sanitizer build) never makes them.
set(SNAKE_MAN_DIR ${PROJECT_BINARY_DIR}/man)
set(SNAKE_MAN_PAGES "")
foreach(program snake-console snake-servo-sim)
  set(page ${SNAKE_MAN_DIR}/${program}.1)
  set(keymap_arg "")
  set(keymap_dep "")
  if(program STREQUAL "snake-console")
    set(keymap_arg -DKEYMAP=${PROJECT_SOURCE_DIR}/keymaps/default.toml)
    set(keymap_dep ${PROJECT_SOURCE_DIR}/keymaps/default.toml)
  endif()
  add_custom_command(
    OUTPUT ${page}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SNAKE_MAN_DIR}
    COMMAND ${CMAKE_COMMAND} -DBIN=$<TARGET_FILE:${program}>
            -DINCLUDE=${PROJECT_SOURCE_DIR}/dist/man/${program}.man -DVERSION=${PROJECT_VERSION}
            ${keymap_arg} -DOUT=${page} -P ${PROJECT_SOURCE_DIR}/dist/man/man_page.cmake
    DEPENDS ${program} ${PROJECT_SOURCE_DIR}/dist/man/${program}.man
            ${PROJECT_SOURCE_DIR}/dist/man/man_page.cmake ${keymap_dep}
    COMMENT "Writing the man page ${program}.1 from ${program} --help"
    VERBATIM)
  list(APPEND SNAKE_MAN_PAGES ${page})
endforeach()
add_custom_target(snake-man-pages ALL DEPENDS ${SNAKE_MAN_PAGES})
install(FILES ${SNAKE_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

# One completion file serves both programs; bash-completion loads it by the command's name.
install(FILES dist/bash-completion/snake-console
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
install(FILES dist/bash-completion/snake-console
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME snake-servo-sim)

# The udev rule goes where Debian 12's udev reads packaged rules, /lib/udev/rules.d, when the
# install is the system's (prefix /usr, as in the .deb: CPack installs with prefix /usr under a
# DESTDIR, which file(INSTALL) prepends); any other prefix keeps it inside the prefix
# (P/lib/udev/rules.d), so `cmake --install build --prefix ~/x` writes nothing outside ~/x.
# Decided at install time, because --prefix is only known then.
install(CODE "
  set(snake_rule \"${PROJECT_SOURCE_DIR}/dist/udev/60-snake-console.rules\")
  string(REGEX REPLACE \"/+$\" \"\" snake_prefix \"\${CMAKE_INSTALL_PREFIX}\")
  if(snake_prefix STREQUAL \"/usr\")
    set(snake_udev_dir \"/lib/udev/rules.d\")
  else()
    set(snake_udev_dir \"\${CMAKE_INSTALL_PREFIX}/lib/udev/rules.d\")
  endif()
  file(INSTALL DESTINATION \"\${snake_udev_dir}\" TYPE FILE FILES \"\${snake_rule}\")
")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME snake-console)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "snake-console")
set(CPACK_PACKAGE_CONTACT "snake-console maintainers <snake-console@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "terminal console that drives modular snake robots with gaits")
set(CPACK_PACKAGE_DESCRIPTION
    "An operator console for modular snake robots (16 or 32 Dynamixel servos): gaits as sine\n"
    "waves along the body, keyframe sequences, live tuning, every servo on one terminal screen,\n"
    "and a safety supervisor that ends every failure in a safe, visible state. A dry run with\n"
    "simulated servos and snake-servo-sim, a servo emulator on a pseudo-terminal, need no\n"
    "hardware.")
string(REPLACE ";" "" CPACK_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Depends from the Debian packages that hold the shared libraries the binaries link
# (dpkg-shlibdeps, in dpkg-dev).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "udev")
set(CPACK_STRIP_FILES ON)
include(CPack)
