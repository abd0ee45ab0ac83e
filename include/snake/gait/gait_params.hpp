#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snake/gait/gait_spec.hpp"

namespace snake {

/// A live-tunable number inside a GaitSpec, named by its path.
struct ParamRef {
  std::string path;  ///< e.g. "lateral.amplitude_deg", "rear.lateral.phase_deg"
  double* value = nullptr;
  ParamRange range;
};

/// Every tunable parameter of a gait, in a stable order: the vertical then the lateral wave
/// (base keys, profile scales, extra components "AXIS.componentK.KEY"), each segment's own values
/// ("SEGMENT.AXIS.KEY"), then the corner bend ("corner_bend.KEY"). The pointers stay valid as
/// long as the spec is neither moved nor restructured.
std::vector<ParamRef> gait_params(GaitSpec& spec);

/// The parameter at `path`, or nothing.
std::optional<ParamRef> find_gait_param(GaitSpec& spec, std::string_view path);

/// The range a parameter gets when its gait file declares none, chosen by its last key.
ParamRange default_param_range(std::string_view key);

/// The range of the parameter at `path`: the one its gait file declares, else the default for
/// its last key. Allocation-free.
ParamRange param_range(const GaitSpec& spec, std::string_view path);

/// `value` limited to `range`; never NaN. +inf gives range.max and -inf range.min; NaN gives the
/// value of the range nearest 0 (the neutral value: no wave, no offset). A NaN bound limits
/// nothing. The control loop refuses non-finite values before it gets here: this is the last
/// line, not the check (see finite_in_range).
double clamp_to_range(double value, const ParamRange& range);

}  // namespace snake
