// The report's drawing pieces: escaped text, numbers, nice ticks, plot frames, axes, state bands,
// event lines and decimated series paths, all appended to one string as SVG.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "snake/control/tick_record.hpp"
#include "snake/replay/recording.hpp"

namespace snake::report {

/// `text` with &, <, >, " and ' as entities and control characters (which XML refuses) as '?'.
void append_escaped(std::string& out, std::string_view text);
std::string escaped(std::string_view text);
/// `v` with `decimals` digits after the point, through to_chars (no locale: never "1,5").
void append_number(std::string& out, double v, int decimals);
std::string number_text(double v, int decimals);

/// Round tick values covering [lo, hi]: steps of 1, 2 or 5 times a power of ten.
struct Ticks {
  std::vector<double> values;
  int decimals = 0;  ///< enough to tell two neighbouring ticks apart
  double lo = 0.0;   ///< the axis range: the first and last tick
  double hi = 1.0;
};
/// About `target` intervals over [lo, hi], the range widened to whole steps (for value axes) or
/// the ticks kept inside it (`inside`, for a time axis that must end at the data's ends).
Ticks nice_ticks(double lo, double hi, int target, bool inside);

// The margins around every plot area: room for the value labels left, the unit right and the
// unit label above, the time labels below.
inline constexpr double kLeft = 56.0;
inline constexpr double kRight = 30.0;
inline constexpr double kAbove = 16.0;
inline constexpr double kBelow = 22.0;

/// A plot area in pixels and the time and value ranges its edges stand for.
struct PlotFrame {
  double left = 0.0, top = 0.0, width = 1.0, height = 1.0;
  double t0 = 0.0, t1 = 1.0;  ///< seconds at the left and right edges
  double v0 = 0.0, v1 = 1.0;  ///< values at the bottom and top edges
  double x(double t) const { return left + (t - t0) / (t1 - t0) * width; }
  double y(double v) const { return top + height - (v - v0) / (v1 - v0) * height; }
  double bottom() const { return top + height; }
  double right() const { return left + width; }
};

/// "2.500 s (tick 250) fault: TEXT": an event as its tooltip says it (not escaped).
std::string event_title(const RecordedEvent& event);

/// One stretch of the run in one state, [t0_s, t1_s).
struct StateSpan {
  MotionState state = MotionState::Disarmed;
  double t0_s = 0.0;
  double t1_s = 0.0;
};
/// The recording's states as spans; each row lasts until the next (the last until `end_s`).
std::vector<StateSpan> state_spans(const Recording& recording, double end_s);

/// The horizontal axis along the frame's bottom: ticks, their labels (when `labels`) and the
/// unit ("s" for time, "m" for the trail).
void append_x_axis(std::string& out, const PlotFrame& frame, const Ticks& ticks, bool labels,
                   std::string_view unit);
/// The value axis along the frame's left edge, grid lines across, labels and the unit.
void append_value_axis(std::string& out, const PlotFrame& frame, const Ticks& ticks,
                       std::string_view unit);
/// The state spans as rectangles filling the frame's height (class "band st-<state>"), with a
/// <title> each when `titles`.
void append_state_bands(std::string& out, const PlotFrame& frame,
                        const std::vector<StateSpan>& spans, bool titles);
/// Faults, warnings and marks as vertical lines across the frame (behind the series).
void append_event_lines(std::string& out, const PlotFrame& frame,
                        const std::vector<RecordedEvent>& events);

/// Which per-module vector of a row a series reads.
using ModuleSignal = std::vector<double> TickRecord::*;
/// The series of module `module` as one <path class="series s-NAME" data-module data-series>:
/// per pixel column of the frame the lowest and the highest value, in time order; NaN starts a
/// new stretch of the line (a gap).
void append_series(std::string& out, const PlotFrame& frame, const std::vector<TickRecord>& rows,
                   ModuleSignal signal, std::size_t module, std::string_view name);

/// The lowest and highest finite value of `signal` over every module and row; false when none.
bool value_range(const std::vector<TickRecord>& rows, std::initializer_list<ModuleSignal> signals,
                 double& lo, double& hi);

/// The body's trail on the ground (x_m, y_m) top-down at one scale for both axes, `width` pixels
/// wide: a <path data-series="trail">, start and end dots, the faults and marks where they
/// happened (trail.cpp).
void append_trail(std::string& out, const Recording& recording, int width);

}  // namespace snake::report
