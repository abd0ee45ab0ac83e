#include "snake/gait/sequence_player.hpp"

namespace snake {

const char* sequence_mode_name(SequenceMode mode) {
  switch (mode) {
    case SequenceMode::Moving:
      return "moving";
    case SequenceMode::Holding:
      return "holding";
    case SequenceMode::Waiting:
      return "waiting for you: next / back";
    case SequenceMode::Paused:
      return "paused";
    case SequenceMode::Backing:
      return "stepping back";
    case SequenceMode::Done:
      return "done";
  }
  return "?";
}

}  // namespace snake
