#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "snake/control/actions.hpp"
#include "snake/core/spsc_queue.hpp"

namespace snake {

/// Who sent a command. Each producer owns one single-producer queue into the control loop, so
/// that the keyboard, a gamepad, a script and a remote client submit concurrently without locks
/// and without one starving another.
enum class CommandSource : std::uint8_t { Keyboard, Gamepad, Script, Remote };
inline constexpr std::size_t kCommandSources = 4;

const char* command_source_name(CommandSource source);

/// One bounded lock-free queue per producer; the control tick drains them all, in source order.
/// A full queue refuses the command and counts it, and the count reaches the snapshot: a lost
/// command is always shown, never silent.
class CommandQueues {
 public:
  static constexpr std::size_t kCapacity = 256;

  /// The producer thread of `source` only (one thread per source). False when its queue is full.
  bool push(CommandSource source, const Command& command) {
    const auto i = static_cast<std::size_t>(source);
    if (queues_[i].push(command)) return true;
    refused_[i].fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  /// Control thread only: the next command of any source, keyboard first.
  std::optional<Command> pop() {
    for (auto& q : queues_) {
      if (std::optional<Command> c = q.pop()) return c;
    }
    return std::nullopt;
  }

  /// Commands refused because a queue was full, all sources. Any thread.
  std::uint64_t refused() const {
    std::uint64_t n = 0;
    for (const auto& r : refused_) n += r.load(std::memory_order_relaxed);
    return n;
  }

 private:
  std::array<SpscQueue<Command, kCapacity>, kCommandSources> queues_;
  std::array<std::atomic<std::uint64_t>, kCommandSources> refused_{};
};

}  // namespace snake
