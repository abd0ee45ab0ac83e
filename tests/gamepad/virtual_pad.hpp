// SDL's virtual joysticks standing in for pads in tests: an Xbox-like pad SDL maps, a generic one
// it does not, attached for a test's lifetime.
#pragma once

#include <SDL.h>

#include <array>
#include <atomic>
#include <catch2/catch.hpp>
#include <string>

namespace snake::test {

/// What a virtual pad's feedback callbacks received.
struct FeedbackLog {
  std::atomic<int> rumbles{0};  ///< SDL's poll thread calls back while a test reads
  Uint16 low = 0, high = 0;
  std::atomic<int> leds{0};
  std::array<Uint8, 3> led{};
};

inline int SDLCALL record_rumble(void* userdata, Uint16 low, Uint16 high) {
  auto* log = static_cast<FeedbackLog*>(userdata);
  if (low != 0 || high != 0) {  // SDL stops a rumble with 0, 0 when it runs out
    ++log->rumbles;
    log->low = low;
    log->high = high;
  }
  return 0;
}

inline int SDLCALL record_led(void* userdata, Uint8 r, Uint8 g, Uint8 b) {
  auto* log = static_cast<FeedbackLog*>(userdata);
  ++log->leds;
  log->led = {r, g, b};
  return 0;
}

inline constexpr Uint16 kXboxVendor = 0x045e;  // Microsoft
inline constexpr Uint16 kXbox360Product = 0x028e;

inline SDL_VirtualJoystickDesc xbox_desc(const char* name) {
  SDL_VirtualJoystickDesc d;
  SDL_zero(d);
  d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  d.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
  d.naxes = 6;
  d.nbuttons = 15;  // a..dpright, in SDL's order: SDL maps virtual button i to button i
  d.vendor_id = kXboxVendor;
  d.product_id = kXbox360Product;
  d.name = name;
  return d;
}

inline SDL_VirtualJoystickDesc generic_desc(const char* name) {
  SDL_VirtualJoystickDesc d;
  SDL_zero(d);
  d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  d.type = SDL_JOYSTICK_TYPE_UNKNOWN;
  d.naxes = 3;
  d.nbuttons = 5;
  d.vendor_id = 0;  // nothing SDL could know a layout for
  d.name = name;
  return d;
}

/// A virtual joystick attached for the test's lifetime, driven through its own handle.
class VirtualPad {
 public:
  explicit VirtualPad(const SDL_VirtualJoystickDesc& desc) {
    const int index = SDL_JoystickAttachVirtualEx(&desc);
    REQUIRE(index >= 0);
    joystick_ = SDL_JoystickOpen(index);
    REQUIRE(joystick_ != nullptr);
    id = SDL_JoystickInstanceID(joystick_);
  }
  ~VirtualPad() { detach(); }
  VirtualPad(const VirtualPad&) = delete;
  VirtualPad& operator=(const VirtualPad&) = delete;

  void button(int index, bool down) {
    REQUIRE(SDL_JoystickSetVirtualButton(joystick_, index, down ? 1 : 0) == 0);
  }
  void axis(int index, Sint16 value) {
    REQUIRE(SDL_JoystickSetVirtualAxis(joystick_, index, value) == 0);
  }
  /// The joystick button SDL's mapping reads as `button` (the Xbox 360 layout has the shoulders at
  /// 4 and 5, not at SDL's own indices 9 and 10); -1 when the mapping has none.
  int joystick_button_for(SDL_GameControllerButton button) const {
    SDL_GameController* gc = SDL_GameControllerFromInstanceID(id);
    if (gc == nullptr) {
      for (int i = 0; i < SDL_NumJoysticks() && gc == nullptr; ++i) {
        if (SDL_JoystickGetDeviceInstanceID(i) == id) gc = SDL_GameControllerOpen(i);
      }
    }
    if (gc == nullptr) return -1;
    const SDL_GameControllerButtonBind bind = SDL_GameControllerGetBindForButton(gc, button);
    return bind.bindType == SDL_CONTROLLER_BINDTYPE_BUTTON ? bind.value.button : -1;
  }
  std::string guid() const {
    char text[33] = {};
    SDL_JoystickGetGUIDString(SDL_JoystickGetGUID(joystick_), text, sizeof text);
    return text;
  }
  /// Unplugs it: by its current device index, which moves as other devices come and go.
  void detach() {
    if (joystick_ == nullptr) return;
    SDL_JoystickClose(joystick_);
    joystick_ = nullptr;
    for (int i = 0; i < SDL_NumJoysticks(); ++i) {
      if (SDL_JoystickGetDeviceInstanceID(i) == id) {
        SDL_JoystickDetachVirtual(i);
        return;
      }
    }
  }

  SDL_JoystickID id = -1;

 private:
  SDL_Joystick* joystick_ = nullptr;
};

}  // namespace snake::test
