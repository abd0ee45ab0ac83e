// Polls SDL's game controllers and joysticks on a thread of its own and carries feedback to them.
#include "snake/gamepad/gamepad_service.hpp"

#include <SDL.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <thread>
#include <utility>

#include "controller_db.hpp"
#include "snake/core/process_clock.hpp"

namespace snake {

// The shared types name SDL's buttons, axes and power levels by position: keep them in step.
static_assert(kPadButtons == SDL_CONTROLLER_BUTTON_MAX);
static_assert(kPadAxes == SDL_CONTROLLER_AXIS_MAX);
static_assert(static_cast<int>(PadAxis::TriggerLeft) == SDL_CONTROLLER_AXIS_TRIGGERLEFT);
static_assert(static_cast<int>(PadButton::Touchpad) == SDL_CONTROLLER_BUTTON_TOUCHPAD);
static_assert(static_cast<int>(PadPower::Unknown) == SDL_JOYSTICK_POWER_UNKNOWN);
static_assert(static_cast<int>(PadPower::Wired) == SDL_JOYSTICK_POWER_WIRED);

namespace {

// SDL is process-wide: a second service would SDL_Quit under the first one.
std::atomic<bool> g_service_open{false};

// Bounds for what a device may claim, so a broken descriptor cannot make every poll huge.
constexpr int kMaxRawAxes = 64;
constexpr int kMaxRawButtons = 128;
constexpr std::uint32_t kMaxRumbleMs = 2000;

PadPower power_of(SDL_JoystickPowerLevel level) {
  switch (level) {
    case SDL_JOYSTICK_POWER_EMPTY:
      return PadPower::Empty;
    case SDL_JOYSTICK_POWER_LOW:
      return PadPower::Low;
    case SDL_JOYSTICK_POWER_MEDIUM:
      return PadPower::Medium;
    case SDL_JOYSTICK_POWER_FULL:
      return PadPower::Full;
    case SDL_JOYSTICK_POWER_WIRED:
      return PadPower::Wired;
    default:
      return PadPower::Unknown;
  }
}

std::string guid_text(SDL_JoystickGUID guid) {
  char text[33] = {};  // 32 hex digits and the terminator, as SDL_JoystickGetGUIDString asks
  SDL_JoystickGetGUIDString(guid, text, static_cast<int>(sizeof text));
  return text;
}

std::string name_or(const char* name, const char* fallback) {
  return name != nullptr && name[0] != '\0' ? name : fallback;
}

}  // namespace

double normalise_stick(int value) {
  const double v = value < 0 ? value / 32768.0 : value / 32767.0;
  return std::clamp(v, -1.0, 1.0);
}

double normalise_trigger(int value) {
  return std::clamp(value / 32767.0, 0.0, 1.0);
}

struct GamepadService::Pad {
  SDL_GameController* controller = nullptr;  ///< null: a joystick SDL has no mapping for
  SDL_Joystick* joystick = nullptr;          ///< the controller's own when there is one
  PadState state;

  Pad() = default;
  Pad(const Pad&) = delete;
  Pad& operator=(const Pad&) = delete;
  ~Pad() {
    if (controller != nullptr) {
      SDL_GameControllerClose(controller);
    } else if (joystick != nullptr) {
      SDL_JoystickClose(joystick);
    }
  }
};

GamepadOpenResult GamepadService::open(const GamepadOptions& options) {
  GamepadOpenResult result;
  if (!std::isfinite(options.poll_hz) || options.poll_hz < kMinPollHz ||
      options.poll_hz > kMaxPollHz) {
    result.error = fmt::format("the gamepad poll rate must be {}..{} Hz, not {}", kMinPollHz,
                               kMaxPollHz, options.poll_hz);
    return result;
  }
  bool expected = false;
  if (!g_service_open.compare_exchange_strong(expected, true)) {
    result.error = "the gamepad service is already open";
    return result;
  }
  // Override: an environment variable must not give SDL the console's SIGINT/SIGTERM.
  SDL_SetHintWithPriority(SDL_HINT_NO_SIGNAL_HANDLERS, "1", SDL_HINT_OVERRIDE);
  SDL_SetHintWithPriority(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1", SDL_HINT_OVERRIDE);
  // The terminal belongs to the console's screen: SDL's own log lines (stderr by default) would
  // scribble over it. Errors reach us through return values and SDL_GetError() instead.
  SDL_LogSetOutputFunction([](void*, int, SDL_LogPriority, const char*) {}, nullptr);
  // SDL_INIT_JOYSTICK brings the events subsystem with it (SDL_InitSubSystem adds it); no video.
  if (SDL_Init(SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) != 0) {
    result.error = std::string("SDL could not start its joystick subsystem: ") + SDL_GetError();
    SDL_Quit();
    g_service_open.store(false);
    return result;
  }
  // State is polled, so SDL's joystick and controller events would only fill its queue.
  SDL_JoystickEventState(SDL_IGNORE);
  SDL_GameControllerEventState(SDL_IGNORE);
  result.diagnostics = gamepad_detail::check_controller_config_env();
  if (!options.controller_db.empty()) {
    Diagnostics db = gamepad_detail::load_controller_db(options.controller_db);
    result.diagnostics.insert(result.diagnostics.end(), db.begin(), db.end());
  }
  result.service.reset(new GamepadService(options));
  return result;
}

GamepadService::GamepadService(const GamepadOptions& options) : options_(options) {}

GamepadService::~GamepadService() {
  stop();
  {
    std::lock_guard lock(sdl_mutex_);
    pads_.clear();
  }
  SDL_Quit();
  g_service_open.store(false);
}

std::span<const PadState> GamepadService::poll() {
  if (running()) return {};
  std::lock_guard lock(sdl_mutex_);
  poll_locked();
  return sample_;
}

void GamepadService::poll_locked() {
  SDL_GameControllerUpdate();  // SDL_JoystickUpdate: reads the devices and detects hotplug
  follow_hotplug();
  apply_feedback();
  sample_.resize(pads_.size());
  for (std::size_t p = 0; p < pads_.size(); ++p) {
    Pad& pad = *pads_[p];
    PadState& s = pad.state;
    if (pad.controller != nullptr) {
      for (std::size_t b = 0; b < kPadButtons; ++b) {
        s.buttons[b] = SDL_GameControllerGetButton(pad.controller,
                                                   static_cast<SDL_GameControllerButton>(b)) != 0;
      }
      for (std::size_t a = 0; a < kPadAxes; ++a) {
        const int v =
            SDL_GameControllerGetAxis(pad.controller, static_cast<SDL_GameControllerAxis>(a));
        s.axes[a] = a >= static_cast<std::size_t>(PadAxis::TriggerLeft) ? normalise_trigger(v)
                                                                        : normalise_stick(v);
      }
    }
    for (std::size_t a = 0; a < s.raw_axes.size(); ++a) {
      s.raw_axes[a] = normalise_stick(SDL_JoystickGetAxis(pad.joystick, static_cast<int>(a)));
    }
    for (std::size_t b = 0; b < s.raw_buttons.size(); ++b) {
      s.raw_buttons[b] = SDL_JoystickGetButton(pad.joystick, static_cast<int>(b)) != 0 ? 1 : 0;
    }
    s.power = power_of(SDL_JoystickCurrentPowerLevel(pad.joystick));
    sample_[p] = s;
  }
  polls_.fetch_add(1, std::memory_order_relaxed);
}

void GamepadService::follow_hotplug() {
  const int count = SDL_NumJoysticks();
  seen_ids_.clear();
  for (int index = 0; index < count; ++index) {
    const SDL_JoystickID id = SDL_JoystickGetDeviceInstanceID(index);
    if (id < 0) continue;
    seen_ids_.push_back(id);
    const auto known = [id](const std::unique_ptr<Pad>& p) { return p->state.instance_id == id; };
    if (std::any_of(pads_.begin(), pads_.end(), known)) continue;
    // A device that would not open (no permission) is tried once, not at every poll.
    if (std::find(failed_ids_.begin(), failed_ids_.end(), id) != failed_ids_.end()) continue;
    auto pad = std::make_unique<Pad>();
    if (SDL_IsGameController(index)) {
      pad->controller = SDL_GameControllerOpen(index);
      if (pad->controller != nullptr)
        pad->joystick = SDL_GameControllerGetJoystick(pad->controller);
    }
    if (pad->joystick == nullptr) {
      if (pad->controller != nullptr) SDL_GameControllerClose(pad->controller);
      pad->controller = nullptr;
      pad->joystick = SDL_JoystickOpen(index);
    }
    if (pad->joystick == nullptr || SDL_JoystickInstanceID(pad->joystick) != id) {
      failed_ids_.push_back(id);
      continue;
    }
    PadState& s = pad->state;
    s.instance_id = id;
    s.mapped = pad->controller != nullptr;
    // The device's own name: a mapping's name is the layout's, shared by every pad SDL gave the
    // same automatic mapping (the first one's name).
    s.name = name_or(SDL_JoystickName(pad->joystick), s.mapped ? "game controller" : "joystick");
    s.guid = guid_text(SDL_JoystickGetGUID(pad->joystick));
    s.raw_axes.assign(
        static_cast<std::size_t>(std::clamp(SDL_JoystickNumAxes(pad->joystick), 0, kMaxRawAxes)),
        0.0);
    s.raw_buttons.assign(static_cast<std::size_t>(
                             std::clamp(SDL_JoystickNumButtons(pad->joystick), 0, kMaxRawButtons)),
                         0);
    if (led_colour_) set_led(*pad);
    pads_.push_back(std::move(pad));
  }
  const auto gone = [this](const std::unique_ptr<Pad>& p) {
    return SDL_JoystickGetAttached(p->joystick) == SDL_FALSE ||
           std::find(seen_ids_.begin(), seen_ids_.end(), p->state.instance_id) == seen_ids_.end();
  };
  pads_.erase(std::remove_if(pads_.begin(), pads_.end(), gone), pads_.end());
  const auto unplugged = [this](int id) {
    return std::find(seen_ids_.begin(), seen_ids_.end(), id) == seen_ids_.end();
  };
  failed_ids_.erase(std::remove_if(failed_ids_.begin(), failed_ids_.end(), unplugged),
                    failed_ids_.end());
}

void GamepadService::set_led(Pad& pad) {
  const auto& c = *led_colour_;
  const int r = pad.controller != nullptr
                    ? SDL_GameControllerSetLED(pad.controller, c[0], c[1], c[2])
                    : SDL_JoystickSetLED(pad.joystick, c[0], c[1], c[2]);
  std::lock_guard lock(feedback_mutex_);
  ++(r == 0 ? counts_.led_done : counts_.led_unsupported);
}

void GamepadService::apply_feedback() {
  Feedback f;
  {
    std::lock_guard lock(feedback_mutex_);
    if (!feedback_.led_pending && !feedback_.rumble_strength) return;
    f = feedback_;
    feedback_ = Feedback{};
  }
  if (f.led_pending) {
    led_colour_ = std::array<std::uint8_t, 3>{f.led[0], f.led[1], f.led[2]};
    for (auto& pad : pads_) set_led(*pad);
  }
  if (f.rumble_strength) {
    const auto level = static_cast<Uint16>(std::lround(*f.rumble_strength * 65535.0));
    GamepadFeedbackCounts delta;
    for (auto& pad : pads_) {
      if (f.rumble_instance >= 0 && pad->state.instance_id != f.rumble_instance) continue;
      const int r = pad->controller != nullptr
                        ? SDL_GameControllerRumble(pad->controller, level, level, f.rumble_ms)
                        : SDL_JoystickRumble(pad->joystick, level, level, f.rumble_ms);
      ++(r == 0 ? delta.rumble_done : delta.rumble_unsupported);
    }
    std::lock_guard lock(feedback_mutex_);
    counts_.rumble_done += delta.rumble_done;
    counts_.rumble_unsupported += delta.rumble_unsupported;
  }
}

void GamepadService::request_rumble(double strength, std::chrono::milliseconds duration,
                                    int instance_id) {
  if (!std::isfinite(strength)) return;
  strength = std::clamp(strength, 0.0, 1.0);
  const auto ms = static_cast<std::uint32_t>(
      std::clamp<std::chrono::milliseconds::rep>(duration.count(), 1, kMaxRumbleMs));
  std::lock_guard lock(feedback_mutex_);
  Feedback& f = feedback_;
  if (f.rumble_strength) {
    if (f.rumble_instance != instance_id) f.rumble_instance = -1;  // both pads get it
    if (*f.rumble_strength >= strength) {
      f.rumble_ms = std::max(f.rumble_ms, ms);
      return;
    }
  } else {
    f.rumble_instance = instance_id;
  }
  f.rumble_strength = strength;
  f.rumble_ms = std::max(f.rumble_ms, ms);
}

void GamepadService::request_led(std::uint8_t red, std::uint8_t green, std::uint8_t blue) {
  std::lock_guard lock(feedback_mutex_);
  feedback_.led_pending = true;
  feedback_.led[0] = red;
  feedback_.led[1] = green;
  feedback_.led[2] = blue;
}

GamepadFeedbackCounts GamepadService::feedback_counts() const {
  std::lock_guard lock(feedback_mutex_);
  return counts_;
}

bool GamepadService::start(SampleCallback on_sample) {
  if (running_.exchange(true, std::memory_order_acq_rel)) return false;
  stop_.store(false, std::memory_order_release);
  on_sample_ = std::move(on_sample);
  // SDL's thread, not std::thread: SDL keeps per-thread state (its error text) that it frees
  // only for threads it made.
  thread_ = SDL_CreateThread(&GamepadService::thread_main, "snake-gamepad", this);
  if (thread_ == nullptr) {
    running_.store(false, std::memory_order_release);
    return false;
  }
  return true;
}

void GamepadService::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_ != nullptr) {
    SDL_WaitThread(thread_, nullptr);
    thread_ = nullptr;
    on_sample_ = nullptr;
  }
  running_.store(false, std::memory_order_release);
}

int GamepadService::thread_main(void* self) {
  static_cast<GamepadService*>(self)->run();
  return 0;
}

void GamepadService::run() {
  using Clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / poll_hz()));
  auto next = Clock::now();
  while (!stop_.load(std::memory_order_acquire)) {
    {
      std::lock_guard lock(sdl_mutex_);
      poll_locked();
    }
    // Without the SDL lock: the callback (the mapper) never holds up list_joysticks, and only
    // this thread writes sample_ while the thread runs.
    if (on_sample_) on_sample_(sample_, process_seconds());
    next += period;
    const auto now = Clock::now();
    if (next < now) next = now;  // late (a loaded machine): poll again now, never in a burst
    std::this_thread::sleep_until(next);
  }
}

std::string GamepadService::list_joysticks() {
  std::lock_guard lock(sdl_mutex_);
  SDL_JoystickUpdate();
  const int count = SDL_NumJoysticks();
  if (count <= 0) return "no joysticks or game controllers found\n";
  std::string out;
  for (int index = 0; index < count; ++index) {
    const SDL_JoystickID id = SDL_JoystickGetDeviceInstanceID(index);
    const bool mapped = SDL_IsGameController(index) == SDL_TRUE;
    const std::string name = name_or(SDL_JoystickNameForIndex(index), "?");
    // The power level needs an open device: the poll's own, or one opened for the question.
    PadPower power = PadPower::Unknown;
    SDL_Joystick* open = SDL_JoystickFromInstanceID(id);
    if (open != nullptr) {
      power = power_of(SDL_JoystickCurrentPowerLevel(open));
    } else if (SDL_Joystick* j = SDL_JoystickOpen(index); j != nullptr) {
      power = power_of(SDL_JoystickCurrentPowerLevel(j));
      SDL_JoystickClose(j);
    }
    out += fmt::format("{}: instance {}  \"{}\"  GUID {}  {}  power {}\n", index, id, name,
                       guid_text(SDL_JoystickGetDeviceGUID(index)),
                       mapped ? "mapped (game controller)" : "not mapped (raw indices)",
                       pad_power_name(power));
  }
  return out;
}

}  // namespace snake
