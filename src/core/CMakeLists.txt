# core: types every module shares (diagnostics, angle units). No third-party dependencies.
add_library(snake_core diagnostic.cpp did_you_mean.cpp process_clock.cpp)
target_include_directories(snake_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(snake_core PRIVATE snake_warnings)

# snake_build_info: the version and the source revision the binaries were built from, for
# --version and the recordings. The revision is asked of git at every build (revision.cmake
# rewrites the file only when it changed, so nothing recompiles otherwise); a tree without git
# (an unpacked source archive) says "unknown". Its own library: only the two executables link it,
# so a new commit relinks them and not every test.
set(SNAKE_REVISION_CPP ${PROJECT_BINARY_DIR}/generated/build_revision.cpp)
add_custom_target(snake_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${SNAKE_REVISION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/revision.cmake
  BYPRODUCTS ${SNAKE_REVISION_CPP}
  COMMENT "" VERBATIM)
add_library(snake_build_info STATIC ${SNAKE_REVISION_CPP})
add_dependencies(snake_build_info snake_revision)
target_link_libraries(snake_build_info PUBLIC snake_core PRIVATE snake_warnings)
