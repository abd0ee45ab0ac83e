# core: types every module shares (diagnostics, angle units). No third-party dependencies.
add_library(snake_core diagnostic.cpp did_you_mean.cpp process_clock.cpp)
target_include_directories(snake_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(snake_core PRIVATE snake_warnings)
