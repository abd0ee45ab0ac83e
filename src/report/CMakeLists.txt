# report: a recording as one self-contained HTML page (metadata, timeline, per module plots as
# inline SVG, the trail). Pure: text in, text out; no I/O, no fmt (numbers through to_chars).
add_library(snake_report run_report.cpp svg_plot.cpp trail.cpp)
target_link_libraries(snake_report PUBLIC snake_replay snake_control snake_core PRIVATE snake_warnings)
