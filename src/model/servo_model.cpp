#include "snake/model/servo_model.hpp"

namespace snake {

const std::vector<ServoModelInfo>& known_servo_models() {
  // Current limits: factory Current Limit x 2.69 mA; speeds: no-load rpm at 12 V x 6.
  static const std::vector<ServoModelInfo> models = {
      {"xm430-w350", 1020, 80.0, true, 1193 * 2.69, 46.0 * 6.0},
      {"xm430-w210", 1030, 80.0, true, 1193 * 2.69, 77.0 * 6.0},
      {"xm540-w270", 1120, 80.0, true, 2047 * 2.69, 39.0 * 6.0},
      {"xl430-w250", 1060, 72.0, false, 0.0, 57.0 * 6.0},
  };
  return models;
}

std::optional<ServoModelInfo> find_servo_model(std::string_view name) {
  for (const ServoModelInfo& m : known_servo_models()) {
    if (m.name == name) return m;
  }
  return std::nullopt;
}

}  // namespace snake
