#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "snake/core/diagnostic.hpp"
#include "snake/input/gamepad.hpp"

struct SDL_Thread;  // SDL's own thread, so SDL frees what it keeps per thread when it ends

namespace snake {

/// How the gamepad service runs.
struct GamepadOptions {
  double poll_hz = 100.0;  ///< polls per second of the pad thread, finite, kMinPollHz..kMaxPollHz
  std::string controller_db;  ///< an SDL game-controller database file (--controller-db); "": none
};

inline constexpr double kMinPollHz = 10.0;
inline constexpr double kMaxPollHz = 1000.0;

/// How often feedback reached the pads, and how often a pad said it cannot (SDL returned -1:
/// no rumble motor, no LED). Unsupported is not an error.
struct GamepadFeedbackCounts {
  std::uint64_t rumble_done = 0;
  std::uint64_t rumble_unsupported = 0;
  std::uint64_t led_done = 0;
  std::uint64_t led_unsupported = 0;
};

class GamepadService;

/// The service, or why there is none. `service` is null exactly when `error` is not empty.
/// `diagnostics` are the problems of the controller database file and of SDL_GAMECONTROLLERCONFIG
/// (`path:line: error: ...`); the service opens despite them, with the good lines loaded.
struct GamepadOpenResult {
  std::unique_ptr<GamepadService> service;
  std::string error;
  Diagnostics diagnostics;
};

/// The one user of SDL: game controllers and joysticks through SDL2's joystick and
/// game-controller subsystems only (no video, no window). SDL's signal handlers are off (the
/// console owns SIGINT/SIGTERM) and background events are allowed (a terminal has no window to be
/// focused). Besides --controller-db, SDL itself reads mappings from the SDL_GAMECONTROLLERCONFIG
/// environment variable (one mapping a line) when it starts.
///
/// Pads are polled, not evented: every poll updates SDL's joysticks and re-enumerates them, opens
/// the new ones and closes the gone ones, matching pads by instance id (a device index is only
/// used within the poll that reads it). State polling loses nothing when an event queue would
/// overflow or be drained elsewhere, and a held button is seen held every poll without events;
/// SDL's joystick and controller events are switched off so nothing piles up in its queue.
///
/// At most one service is open at a time (SDL is process-wide).
class GamepadService {
 public:
  using SampleCallback = std::function<void(std::span<const PadState>, double now_s)>;

  /// Starts SDL's joystick and game-controller subsystems and loads the controller database.
  /// An error when the options are out of range, SDL cannot start, or a service is already open.
  static GamepadOpenResult open(const GamepadOptions& options);

  ~GamepadService();  ///< stops the thread, closes the pads, SDL_Quit
  GamepadService(const GamepadService&) = delete;
  GamepadService& operator=(const GamepadService&) = delete;

  /// One poll: updates SDL's joysticks, follows hotplug, carries out pending feedback and returns
  /// the connected pads in the order they were connected, every value checked finite and in range.
  /// The poll thread calls it; tests call it directly (while the thread runs it polls nothing and
  /// returns an empty span). The span is valid until the next poll.
  std::span<const PadState> poll();

  /// Starts the poll thread at options.poll_hz: each poll hands its sample to `on_sample` on that
  /// thread, with now_s from process_seconds(); it must not throw (the thread is SDL's, an
  /// exception would end the program). False when already running or when no thread
  /// could be made. Any thread.
  bool start(SampleCallback on_sample);
  /// Stops the poll thread and joins it; nothing is called back afterwards. Any thread but the
  /// poll thread (that is, not from the callback).
  void stop();
  bool running() const { return running_.load(std::memory_order_acquire); }

  /// A short rumble (strength 0..1, non-finite or out of range is clamped to 0..1; duration
  /// clamped to 1..2000 ms) on one pad by instance id, or on every pad with -1. Carried out at the
  /// next poll; several requests before it: the strongest wins. Any thread, never blocks for
  /// longer than a copy.
  void request_rumble(double strength = 1.0,
                      std::chrono::milliseconds duration = std::chrono::milliseconds(200),
                      int instance_id = -1);
  /// The LED colour of every pad that has one, from the next poll on; pads plugged in later get
  /// it too. Any thread.
  void request_led(std::uint8_t red, std::uint8_t green, std::uint8_t blue);

  GamepadFeedbackCounts feedback_counts() const;
  /// Polls done since open (by poll() or the thread). Any thread.
  std::uint64_t poll_count() const { return polls_.load(std::memory_order_relaxed); }
  double poll_hz() const { return options_.poll_hz; }

  /// Text for --list-joysticks: one line per device SDL sees now (index, instance id, name,
  /// GUID, mapped or not, power level), or a line saying there is none. Any thread (it waits
  /// for a running poll to finish).
  std::string list_joysticks();

 private:
  struct Pad;
  struct Feedback {
    std::optional<double> rumble_strength;
    std::uint32_t rumble_ms = 0;
    int rumble_instance = -1;
    bool led_pending = false;
    std::uint8_t led[3] = {0, 0, 0};
  };

  explicit GamepadService(const GamepadOptions& options);
  void poll_locked();
  void follow_hotplug();
  void apply_feedback();
  void set_led(Pad& pad);  ///< to led_colour_, which must be set
  void run();
  static int thread_main(void* self);

  GamepadOptions options_;
  std::mutex sdl_mutex_;  ///< every SDL call after open, and pads_/sample_
  std::vector<std::unique_ptr<Pad>> pads_;
  std::vector<PadState> sample_;
  std::vector<int> seen_ids_;    ///< scratch for follow_hotplug
  std::vector<int> failed_ids_;  ///< plugged-in devices that would not open: not retried

  mutable std::mutex feedback_mutex_;  ///< held only to copy the requests and the counts
  Feedback feedback_;
  std::optional<std::array<std::uint8_t, 3>> led_colour_;  ///< poll thread only
  GamepadFeedbackCounts counts_;

  std::atomic<std::uint64_t> polls_{0};
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  SampleCallback on_sample_;      ///< the poll thread's while it runs
  SDL_Thread* thread_ = nullptr;  ///< SDL_CreateThread's: std::thread would leak SDL's TLS
};

/// SDL's stick value -32768..32767 as -1..1 (both ends reach 1 exactly).
double normalise_stick(int value);
/// SDL's game-controller trigger value 0..32767 as 0..1 (below 0 is 0).
double normalise_trigger(int value);

}  // namespace snake
