#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace snake {

/// Facts about one servo model that the console's limits must respect (Dynamixel e-manual).
struct ServoModelInfo {
  std::string_view name;                      ///< as written in robot profiles, e.g. "xm430-w350"
  int model_number = 0;                       ///< what PING reports
  double firmware_temperature_limit_c = 0.0;  ///< factory Temperature Limit (address 31)
  bool has_current_sensor = false;
  double max_current_ma = 0.0;       ///< factory Current Limit; 0 when there is no current sensor
  double no_load_speed_deg_s = 0.0;  ///< at 12 V
};

/// Every servo model the console knows.
const std::vector<ServoModelInfo>& known_servo_models();
std::optional<ServoModelInfo> find_servo_model(std::string_view name);

}  // namespace snake
