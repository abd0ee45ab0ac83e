# view: pure views, Snapshot -> text canvas (status bar, gait panel, shape, servo table, log,
# overlays, the gamepad tester). No curses, no SDL and no fmt: numbers go through to_chars, so a
# curses program's locale never turns a decimal point into a comma. snake_input gives the
# gamepad's pure types and names (a one-way dependency: input never includes the view).
add_library(snake_view
  text_canvas.cpp
  view_text.cpp
  console_view.cpp
  status_bar.cpp
  gait_panel.cpp
  servo_table.cpp
  servo_history.cpp
  shape_view.cpp
  world_view.cpp
  plot_view.cpp
  log_book.cpp
  log_pane.cpp
  replay_bar.cpp
  log_view.cpp
  servo_detail.cpp
  overlays.cpp
  sequence_panel.cpp
  teach_view.cpp
  sources.cpp
  pad_inputs.cpp
  input_tester.cpp)
target_link_libraries(snake_view PUBLIC snake_control snake_model snake_gait snake_bus snake_input
                                 PRIVATE snake_kinematics snake_warnings)
