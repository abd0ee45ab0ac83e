// The motion sources as the console lists them: a gait or a sequence, with its live parameters.
#include "snake/gait/gait_params.hpp"
#include "snake/view/console_view.hpp"

namespace snake {

SourceInfo gait_source(const GaitSpec& gait, std::vector<std::string> param_paths) {
  SourceInfo s;
  s.name = gait.name;
  s.kind = "gait";
  s.description = gait.description;
  s.path = gait.source_path;
  s.origin = gait.origin;
  for (const std::string& p : param_paths) s.param_ranges.push_back(param_range(gait, p));
  s.param_paths = std::move(param_paths);
  return s;
}

SourceInfo sequence_source(const SequenceSpec& sequence) {
  SourceInfo s;
  s.name = sequence.name;
  s.kind = "sequence";
  s.description = sequence.description;
  s.path = sequence.source_path;
  s.origin = sequence.origin;
  for (const SequenceParam& p : sequence.params) {
    s.param_paths.push_back(p.name);
    s.param_ranges.push_back(p.range);
  }
  for (const SequencePhase& p : sequence.phases) s.phase_gaits.push_back(p.gait_name);
  return s;
}

}  // namespace snake
