// Reading a Coulomb friction coefficient: the range the robot profile and terrain files share.
#pragma once

// Private to the config module: the robot and terrain loaders use it.

#include <optional>
#include <string_view>

#include "toml_reader.hpp"

namespace snake::config {

/// The smallest and largest friction coefficient a file may give. Sliding friction of real
/// surfaces lies well inside: wet ice and PTFE are about 0.02-0.05, rubber on dry concrete about
/// 1, the grippiest rubbers about 2. Zero would leave slip unresisted and the locomotion model's
/// motion undetermined; more than 3 is a slip of the keyboard (30 for 0.30).
inline constexpr double kMinFriction = 0.01;
inline constexpr double kMaxFriction = 3.0;

/// The coefficient at `key` of `r`'s table, checked finite and within [kMinFriction,
/// kMaxFriction]; a problem is a diagnostic at the value and gives nothing.
inline std::optional<double> read_friction(TableReader& r, std::string_view key, bool required) {
  return r.number(key, required, kMinFriction, kMaxFriction);
}

}  // namespace snake::config
