// Fuzz target for the recording reader (parse_recording): any bytes give a recording or an error
// naming file:line:col, never a crash, a hang or a non-finite value kept; what loads snapshots.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "snake/replay/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  const std::optional<snake::Recording> rec = snake::parse_recording(text, "fuzz.csv", error);
  if (!rec) {
    if (error.rfind("fuzz.csv:", 0) != 0) std::abort();  // every error names the file
    return 0;
  }
  for (const snake::TickRecord& r : rec->rows) {
    if (r.goal_deg.size() != rec->modules || !std::isfinite(r.t_s)) std::abort();
    for (const double g : r.goal_deg) {
      if (std::isinf(g)) std::abort();  // NaN is a missing value; infinity never loads
    }
  }
  snake::LoopSnapshot s;
  for (std::size_t row = 0; row < rec->rows.size(); row += 1 + rec->rows.size() / 8) {
    snake::replay_snapshot(*rec, row, s);
  }
  return 0;
}
