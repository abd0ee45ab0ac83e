// The servo table: one row per module, desired -> goal -> actual, and what is wrong with it.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "snake/bus/protocol.hpp"
#include "snake/control/limiter.hpp"
#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

// The same margins as the supervisor's thermal protection: it derates from the limit minus 10 C
// and stops the gait at the limit minus 5 C, so WARM and HOT name exactly those two stages.
constexpr double kWarmBelowLimitC = 10.0;
constexpr double kHotBelowLimitC = 5.0;
// As the supervisor's current warning; past the limit itself the gait stops.
constexpr double kCurrentWarnShare = 0.8;
// A servo following a gait lags by about one tick (about 1 deg at the shipped gaits' speeds);
// several degrees means it is loaded or blocked, tens of degrees that it is not following at all.
constexpr double kErrorWarnDeg = 5.0;
constexpr double kErrorFaultDeg = 15.0;
/// The sparkline's full scale never drops below this, so servo noise does not fill the blocks.
constexpr double kSparkMinScaleDeg = 2.0;

struct Column {
  std::string_view name;
  int width;
};
// mod id ax desired goal actual err mA °C V: 60 cells, which leaves 20 for flags at 80 columns.
constexpr std::array<Column, 10> kColumns{{{"mod", 4},
                                           {"id", 4},
                                           {"ax", 3},
                                           {"desired", 8},
                                           {"goal", 8},
                                           {"actual", 8},
                                           {"err", 7},
                                           {"mA", 6},
                                           {"°C", 6},
                                           {"V", 6}}};
constexpr int kNumbersWidth = 60;
constexpr int kFlagsGap = 2;
constexpr int kFlagsWide = 20;  ///< the flags column when a sparkline sits beside it
constexpr int kSparkMin = 10;

std::string_view hardware_error_short(dxl2::HardwareError bit) {
  switch (bit) {
    case dxl2::HardwareError::InputVoltage:
      return "VOLTAGE";
    case dxl2::HardwareError::Overheating:
      return "OVERHEAT";
    case dxl2::HardwareError::Encoder:
      return "ENCODER";
    case dxl2::HardwareError::ElectricalShock:
      return "SHOCK";
    case dxl2::HardwareError::Overload:
      return "OVERLOAD";
  }
  return "HWERR";
}

struct Flag {
  std::string text;
  Role role;
};

std::vector<Flag> flags_of(const RobotModel* robot, const ServoFeedback& f, std::uint8_t clamps) {
  std::vector<Flag> out;
  if (f.stale) out.push_back({"STALE", Role::Stale});
  if (clamps != 0) out.push_back({"CLAMP", Role::Warn});
  if (robot != nullptr && f.ever_read) {
    if (f.temperature_c >= robot->temperature_limit_c - kHotBelowLimitC) {
      out.push_back({"HOT", Role::Fault});
    } else if (f.temperature_c >= robot->temperature_limit_c - kWarmBelowLimitC) {
      out.push_back({"WARM", Role::Warn});
    }
  }
  std::uint8_t known = 0;
  for (const dxl2::HardwareError bit : dxl2::kHardwareErrors) {
    known = static_cast<std::uint8_t>(known | static_cast<std::uint8_t>(bit));
    if (dxl2::has_hardware_error(f.hardware_error, bit)) {
      out.push_back({std::string(hardware_error_short(bit)), Role::Fault});
    }
  }
  const auto unknown = static_cast<std::uint8_t>(f.hardware_error & ~known);
  for (int b = 0; b < 8; ++b) {
    if ((unknown >> b) & 1) {
      out.push_back({view::cat({"BIT", view::integer(static_cast<long long>(b))}), Role::Fault});
    }
  }
  if (f.alert) out.push_back({"ALERT", Role::Fault});
  return out;
}

}  // namespace

void draw_servo_table(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                      const LoopSnapshot& snapshot, const ServoHistory& history,
                      const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  if (h <= 0) return;
  const RobotModel* robot = info.robot;
  const std::size_t n =
      std::min({snapshot.desired_deg.size(), snapshot.goal_deg.size(), snapshot.feedback.size()});

  // Layout: the numbers, then the flags, then a sparkline where there is room for one.
  const int rest = w - kNumbersWidth - kFlagsGap;
  int flags_w = std::max(0, rest);
  int spark_w = 0;
  if (rest >= kFlagsWide + 1 + kSparkMin) {
    flags_w = kFlagsWide;
    spark_w = std::min(static_cast<int>(ServoHistory::kSamples), rest - kFlagsWide - 1);
  }
  const int flags_x = kNumbersWidth + kFlagsGap;
  const int spark_x = flags_x + flags_w + 1;

  // Which rows: the scroll position is clamped so the last page is full, never blank.
  const auto rows_avail = static_cast<std::size_t>(h - 1);
  const std::size_t max_scroll = n > rows_avail ? n - rows_avail : 0;
  std::size_t first = std::min(ui.table_scroll, max_scroll);
  // The cursor's row is always in view: the scroll follows it.
  const std::size_t cursor = n > 0 ? std::min(ui.servo_cursor, n - 1) : 0;
  auto rows_from = [&](std::size_t from) {
    std::size_t rows = std::min(rows_avail, n - from);
    if (from + rows < n && rows > 0) --rows;  // the last line says how many more
    return rows;
  };
  if (cursor < first) first = cursor;
  while (first < max_scroll && cursor >= first + rows_from(first)) ++first;
  std::size_t shown = rows_from(first);
  const bool more_below = first + shown < n;

  // One scale for every sparkline shown, so rows compare at a glance.
  std::vector<std::vector<double>> sparks(shown);
  double scale = kSparkMinScaleDeg;
  if (spark_w > 0) {
    for (std::size_t r = 0; r < shown; ++r) {
      sparks[r] = history.recent(first + r, static_cast<std::size_t>(spark_w));
      for (const double v : sparks[r]) scale = std::max(scale, v);
    }
  }

  int col = 0;
  for (const Column& c : kColumns) {
    const std::string_view name = info.ascii && c.name == "°C" ? std::string_view("C") : c.name;
    area.put(col, 0, view::pad_left(name, c.width), Role::Title);
    col += c.width;
  }
  area.put(flags_x, 0, "flags", Role::Title);
  const std::string above =
      first > 0 ? view::cat({g.up, " ", view::integer(first), " above"}) : std::string();
  const int above_w = first > 0 ? text_width(above) + 1 : 0;
  if (spark_w > 0) {
    std::string full;
    view::append_utf8(full, g.spark.back());
    const std::string scale_text =
        view::cat({full, " = ", view::fixed(scale, 1), info.ascii ? " deg" : g.degree});
    // The scale is what makes the blocks readable: a label is shown whole or not at all.
    const int room = std::min(spark_w, w - spark_x - above_w);
    for (const std::string& label : {view::cat({"|err| recent (", scale_text, ")"}),
                                     view::cat({"|err| ", scale_text}), scale_text}) {
      if (text_width(label) > room) continue;
      area.put(spark_x, 0, label, Role::Title);
      break;
    }
  }
  if (first > 0) area.put_right(0, above, Role::Dim);

  const std::string_view dashes = "--";
  for (std::size_t r = 0; r < shown; ++r) {
    const std::size_t m = first + r;
    const int row = static_cast<int>(r) + 1;
    const ServoFeedback& f = snapshot.feedback[m];
    const std::uint8_t clamps = m < snapshot.clamp_bits.size() ? snapshot.clamp_bits[m] : 0;
    const bool hardware = f.hardware_error != 0 || f.alert;
    // A reading never taken shows "--"; an old one keeps its value, dimmed as stale.
    const bool known = f.ever_read;
    const Role reading = f.stale ? Role::Stale : Role::Normal;
    const double err = snapshot.goal_deg[m] - f.position_deg;

    Role err_role = reading;
    if (!f.stale && std::abs(err) >= kErrorFaultDeg) {
      err_role = Role::Fault;
    } else if (!f.stale && std::abs(err) >= kErrorWarnDeg) {
      err_role = Role::Warn;
    }
    Role current_role = reading;
    Role temp_role = reading;
    Role volt_role = reading;
    if (robot != nullptr && !f.stale) {
      if (std::abs(f.current_ma) >= robot->current_limit_ma) {
        current_role = Role::Fault;
      } else if (std::abs(f.current_ma) >= kCurrentWarnShare * robot->current_limit_ma) {
        current_role = Role::Warn;
      }
    }
    if (robot != nullptr && known) {
      if (f.temperature_c >= robot->temperature_limit_c - kHotBelowLimitC) {
        temp_role = Role::Fault;
      } else if (f.temperature_c >= robot->temperature_limit_c - kWarmBelowLimitC) {
        temp_role = Role::Warn;  // an old but warm reading is still warm
      }
    }
    if (dxl2::has_hardware_error(f.hardware_error, dxl2::HardwareError::InputVoltage)) {
      volt_role = Role::Fault;
    }
    if (dxl2::has_hardware_error(f.hardware_error, dxl2::HardwareError::Overheating)) {
      temp_role = Role::Fault;
    }
    if (dxl2::has_hardware_error(f.hardware_error, dxl2::HardwareError::Overload)) {
      current_role = Role::Fault;
    }

    const std::string id = robot != nullptr && m < robot->modules.size()
                               ? view::integer(static_cast<long long>(robot->modules[m].servo_id))
                               : std::string("?");
    std::string axis = "?";
    if (robot != nullptr && m < robot->modules.size()) {
      axis = std::string(1, axis_letter(robot->axis_of(
                                m, snapshot.on_side ? Orientation::OnSide : Orientation::Upright)));
    }
    const std::array<std::pair<std::string, Role>, 10> cells{{
        {view::integer(m), Role::Dim},
        {id, hardware ? Role::Fault : Role::Normal},
        {axis, Role::Dim},
        {view::fixed(snapshot.desired_deg[m], 1), Role::Normal},
        {view::fixed(snapshot.goal_deg[m], 1), clamps != 0 ? Role::Warn : Role::Normal},
        {known ? view::fixed(f.position_deg, 1) : std::string(dashes), reading},
        {known ? view::fixed(err, 1) : std::string(dashes), err_role},
        // A servo without a current sensor shows its load, marked as a percentage.
        {!known             ? std::string(dashes)
         : f.current_sensed ? view::fixed(f.current_ma, 0)
                            : view::fixed(f.load_percent, 0) + "%",
         current_role},
        {known ? view::fixed(f.temperature_c, 1) : std::string(dashes), temp_role},
        {known ? view::fixed(f.voltage_v, 1) : std::string(dashes), volt_role},
    }};
    // The cursor's row: highlighted where nothing more urgent colours a cell, and marked.
    const bool here = m == cursor;
    auto role_here = [here](Role role) {
      return here && (role == Role::Normal || role == Role::Dim) ? Role::Highlight : role;
    };
    if (here) area.fill(0, row, kNumbersWidth + kFlagsGap + flags_w, 1, U' ', Role::Highlight);
    col = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const int cw = kColumns[c].width;
      area.put(col, row, view::pad_left(cells[c].first, cw), role_here(cells[c].second), cw);
      col += cw;
    }
    if (here) area.put(0, row, g.cursor, Role::Highlight);

    int fx = flags_x;
    for (const Flag& flag : flags_of(robot, f, clamps)) {
      const int room = flags_x + flags_w - fx;
      if (room <= 0) break;
      fx += area.put(fx, row, flag.text, flag.role, room) + 1;
    }

    if (spark_w > 0) {
      const std::size_t levels = g.spark.size();
      int sx = spark_x;
      const auto top = static_cast<double>(levels - 1);
      for (const double v : sparks[r]) {
        const auto k = static_cast<std::size_t>(std::clamp(std::round(v / scale * top), 0.0, top));
        Role role = f.stale ? Role::Stale : Role::Normal;
        if (v >= kErrorFaultDeg) {
          role = Role::Fault;
        } else if (v >= kErrorWarnDeg) {
          role = Role::Warn;
        }
        area.put_char(sx++, row, g.spark[k], role);
      }
    }
  }

  if (more_below) {
    std::string more = view::cat({g.down, " ", view::integer(n - first - shown), " more"});
    const std::string_view chord = view::chord_for(info, "ui.scroll_down");
    if (!chord.empty()) more += view::cat({" (", chord, " scrolls)"});
    area.put(1, static_cast<int>(shown) + 1, more, Role::Dim);
  }
}

}  // namespace snake
