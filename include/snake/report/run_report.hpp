// A recording as one self-contained HTML page: metadata, a timeline of states and events, per
// module plots of angle, current and temperature, the trail on the ground.
#pragma once

#include <string>

#include "snake/replay/recording.hpp"

namespace snake {

/// How run_report_html lays the page out. The defaults fit a laptop screen.
struct ReportOptions {
  /// The page's heading and <title>; empty: "Run report: <the recording's file name>".
  std::string title;
  /// Width in pixels of the timeline and the trail; the module panels are half of it each, two
  /// to a row. Clamped to 400..4000.
  int width_px = 1000;
  /// Who made the page ("snake-console 0.1.0"), for its footer; empty: no footer line.
  std::string generator;
};

/// The report of `recording` as one HTML file that needs nothing else: no scripts, no
/// stylesheets, fonts or images from anywhere, the plots inline SVG. Every element is closed and
/// every attribute quoted, so an XML reader parses it. Each series is a <path> with data-module
/// and data-series ("desired_deg", "present_deg", "current_ma", "temperature_c"; the trail
/// "trail"), events carry data-kind and data-t_s. Long series are reduced to the minimum and the
/// maximum per pixel column (a spike of one tick survives), NaN readings break the line. Pure:
/// no I/O.
std::string run_report_html(const Recording& recording, const ReportOptions& options = {});

}  // namespace snake
