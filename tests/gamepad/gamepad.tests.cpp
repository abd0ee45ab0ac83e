// The SDL gamepad service against SDL's virtual joysticks: no hardware, no window, no video.
// Polls are driven directly (one test runs the thread), so nothing waits on the wall clock
// except that test, with a generous margin.

#include <SDL.h>
#include <signal.h>

#include <array>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <vector>

#include "../temp_dir.hpp"
#include "snake/gamepad/gamepad_service.hpp"
#include "virtual_pad.hpp"

using namespace snake;
using namespace snake::test;
using Catch::Matchers::WithinAbs;

namespace {

std::unique_ptr<GamepadService> open_service(GamepadOptions options = {}) {
  GamepadOpenResult r = GamepadService::open(options);
  INFO(r.error);
  REQUIRE(r.service != nullptr);
  REQUIRE(r.diagnostics.empty());
  return std::move(r.service);
}

const PadState* find_pad(std::span<const PadState> pads, int id) {
  for (const PadState& p : pads) {
    if (p.instance_id == id) return &p;
  }
  return nullptr;
}

// Real devices on the machine may be listed too: count only the test's own.
std::vector<int> ids_of(std::span<const PadState> pads, const std::vector<int>& ours) {
  std::vector<int> out;
  for (const PadState& p : pads) {
    if (std::find(ours.begin(), ours.end(), p.instance_id) != ours.end())
      out.push_back(p.instance_id);
  }
  return out;
}

bool button(const PadState& p, PadButton b) {
  return p.buttons[static_cast<std::size_t>(b)];
}
double axis(const PadState& p, PadAxis a) {
  return p.axes[static_cast<std::size_t>(a)];
}

}  // namespace

TEST_CASE("stick and trigger values are normalised to -1..1 and 0..1", "[gamepad]") {
  CHECK(normalise_stick(-32768) == -1.0);
  CHECK(normalise_stick(32767) == 1.0);
  CHECK(normalise_stick(0) == 0.0);
  CHECK_THAT(normalise_stick(-16384), WithinAbs(-0.5, 1e-9));
  CHECK(normalise_stick(-40000) == -1.0);
  CHECK(normalise_trigger(32767) == 1.0);
  CHECK(normalise_trigger(0) == 0.0);
  CHECK(normalise_trigger(-32768) == 0.0);
  CHECK(normalise_trigger(40000) == 1.0);
}

TEST_CASE("a poll rate that is not finite or out of range is refused", "[gamepad]") {
  for (double hz : {0.0, 5.0, 5000.0, std::nan(""), HUGE_VAL}) {
    GamepadOptions o;
    o.poll_hz = hz;
    GamepadOpenResult r = GamepadService::open(o);
    CHECK(r.service == nullptr);
    CHECK(r.error.find("poll rate must be 10..1000 Hz") != std::string::npos);
  }
}

TEST_CASE("only one service opens at a time, and another opens after it closes", "[gamepad]") {
  auto first = open_service();
  GamepadOpenResult second = GamepadService::open({});
  CHECK(second.service == nullptr);
  CHECK(second.error == "the gamepad service is already open");
  first.reset();
  CHECK(GamepadService::open({}).service != nullptr);
}

TEST_CASE("SDL takes no signal from the console and starts neither video nor audio", "[gamepad]") {
  // SDL installs its SIGINT/SIGTERM handlers only over the default ones (Catch has its own).
  struct sigaction dfl {
  }, catch_int{}, catch_term{};
  dfl.sa_handler = SIG_DFL;
  REQUIRE(::sigaction(SIGINT, &dfl, &catch_int) == 0);
  REQUIRE(::sigaction(SIGTERM, &dfl, &catch_term) == 0);
  auto service = open_service();
  struct sigaction on_int {
  }, on_term{};
  ::sigaction(SIGINT, &catch_int, &on_int);
  ::sigaction(SIGTERM, &catch_term, &on_term);
  CHECK(on_int.sa_handler == SIG_DFL);
  CHECK(on_term.sa_handler == SIG_DFL);
  CHECK(SDL_GetHintBoolean(SDL_HINT_NO_SIGNAL_HANDLERS, SDL_FALSE) == SDL_TRUE);
  CHECK(SDL_GetHintBoolean(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, SDL_FALSE) == SDL_TRUE);
  CHECK(SDL_WasInit(SDL_INIT_VIDEO) == 0);
  CHECK(SDL_WasInit(SDL_INIT_AUDIO) == 0);
  CHECK(SDL_WasInit(SDL_INIT_GAMECONTROLLER) != 0);
}

TEST_CASE("a virtual Xbox pad appears with its name and its buttons and axes by SDL name",
          "[gamepad]") {
  auto service = open_service();
  VirtualPad vpad(xbox_desc("Test Pad"));
  const PadState* p = find_pad(service->poll(), vpad.id);
  REQUIRE(p != nullptr);
  CHECK(p->mapped);
  CHECK(p->name == "Test Pad");
  CHECK(p->guid == vpad.guid());
  CHECK(p->guid.size() == 32);
  CHECK_FALSE(button(*p, PadButton::A));
  CHECK(axis(*p, PadAxis::TriggerLeft) == 0.0);  // a trigger at rest is SDL's axis minimum

  vpad.button(static_cast<int>(PadButton::A), true);
  vpad.button(static_cast<int>(PadButton::DpUp), true);
  vpad.axis(static_cast<int>(PadAxis::LeftX), 32767);
  vpad.axis(static_cast<int>(PadAxis::LeftY), -32768);
  vpad.axis(static_cast<int>(PadAxis::RightX), 16384);
  vpad.axis(static_cast<int>(PadAxis::TriggerRight), 32767);
  p = find_pad(service->poll(), vpad.id);
  REQUIRE(p != nullptr);
  CHECK(button(*p, PadButton::A));
  CHECK(button(*p, PadButton::DpUp));
  CHECK_FALSE(button(*p, PadButton::B));
  CHECK_FALSE(button(*p, PadButton::DpDown));
  CHECK(axis(*p, PadAxis::LeftX) == 1.0);
  CHECK(axis(*p, PadAxis::LeftY) == -1.0);
  CHECK_THAT(axis(*p, PadAxis::RightX), WithinAbs(0.5, 1e-3));
  CHECK(axis(*p, PadAxis::RightY) == 0.0);
  CHECK(axis(*p, PadAxis::TriggerLeft) == 0.0);
  CHECK(axis(*p, PadAxis::TriggerRight) == 1.0);
  // The raw view is there too, in the joystick's own numbering.
  REQUIRE(p->raw_buttons.size() == 15);
  CHECK(p->raw_buttons[0] == 1);
  REQUIRE(p->raw_axes.size() == 6);
  CHECK(p->raw_axes[0] == 1.0);

  vpad.button(static_cast<int>(PadButton::A), false);
  p = find_pad(service->poll(), vpad.id);
  REQUIRE(p != nullptr);
  CHECK_FALSE(button(*p, PadButton::A));
}

TEST_CASE("a joystick SDL has no mapping for gives its raw buttons and axes by index",
          "[gamepad]") {
  auto service = open_service();
  VirtualPad vpad(generic_desc("Odd Stick"));
  vpad.button(4, true);
  vpad.axis(2, -32768);
  vpad.axis(0, 32767);
  const PadState* p = find_pad(service->poll(), vpad.id);
  REQUIRE(p != nullptr);
  CHECK_FALSE(p->mapped);
  CHECK(p->name == "Odd Stick");
  REQUIRE(p->raw_buttons.size() == 5);
  REQUIRE(p->raw_axes.size() == 3);
  CHECK(p->raw_buttons == std::vector<std::uint8_t>{0, 0, 0, 0, 1});
  CHECK(p->raw_axes[0] == 1.0);
  CHECK(p->raw_axes[1] == 0.0);
  CHECK(p->raw_axes[2] == -1.0);
  for (bool b : p->buttons) CHECK_FALSE(b);
  for (double a : p->axes) CHECK(a == 0.0);
}

TEST_CASE("a pad unplugged goes, and plugged in again comes back with a new instance id",
          "[gamepad]") {
  auto service = open_service();
  auto first = std::make_unique<VirtualPad>(xbox_desc("Hotplug Pad"));
  const int first_id = first->id;
  REQUIRE(find_pad(service->poll(), first_id) != nullptr);
  first->detach();
  CHECK(find_pad(service->poll(), first_id) == nullptr);
  VirtualPad again(xbox_desc("Hotplug Pad"));
  CHECK(again.id != first_id);
  const PadState* p = find_pad(service->poll(), again.id);
  REQUIRE(p != nullptr);
  CHECK(p->mapped);
  CHECK(find_pad(service->poll(), first_id) == nullptr);
}

TEST_CASE("two pads are polled apart, in the order they were plugged in", "[gamepad]") {
  auto service = open_service();
  VirtualPad one(xbox_desc("Pad One"));
  REQUIRE(find_pad(service->poll(), one.id) != nullptr);
  VirtualPad two(xbox_desc("Pad Two"));
  two.button(static_cast<int>(PadButton::B), true);
  two.axis(static_cast<int>(PadAxis::LeftX), -32768);
  std::span<const PadState> pads = service->poll();
  CHECK(ids_of(pads, {one.id, two.id}) == std::vector<int>{one.id, two.id});
  const PadState* p1 = find_pad(pads, one.id);
  const PadState* p2 = find_pad(pads, two.id);
  REQUIRE(p1 != nullptr);
  REQUIRE(p2 != nullptr);
  CHECK(p1->name == "Pad One");
  CHECK(p2->name == "Pad Two");
  CHECK_FALSE(button(*p1, PadButton::B));
  CHECK(button(*p2, PadButton::B));
  CHECK(axis(*p1, PadAxis::LeftX) == 0.0);
  CHECK(axis(*p2, PadAxis::LeftX) == -1.0);
  // The first one unplugged: the second stays, under its own id.
  one.detach();
  pads = service->poll();
  CHECK(ids_of(pads, {one.id, two.id}) == std::vector<int>{two.id});
}

TEST_CASE("a controller database maps an unknown joystick and names each bad line", "[gamepad]") {
  std::string guid;
  {
    // The GUID SDL gives the virtual stick (bus, vendor, product, name): stable across starts.
    auto probe = open_service();
    VirtualPad vpad(generic_desc("Odd Stick"));
    guid = vpad.guid();
  }
  // Database GUIDs carry no name CRC (hex digits 4..7): SDL clears it before matching, and moves
  // it into a crc: field only for GUIDs of the vendor/product form, which this one is not.
  guid.replace(4, 4, "0000");
  test::TempDir dir("snake-gamepad");
  const std::string path = dir.file("gamecontrollerdb.txt");
  {
    std::ofstream out(path);
    out << "# my pads\n"
        << "\n"
        << guid << ",Odd Stick mapped,a:b1,b:b4,leftx:a2,lefty:a0~,\n"
        << guid << ",Typo,jump:b0,\n"
        << "not-a-guid,Broken,a:b0,\n"
        << guid << ",Wrong input,a:z9,\n"
        << guid << ",Other platform,nonsense:q,platform:Windows,\n"
        << "03000000000000000000000000000000,Too short\n";
  }
  GamepadOptions options;
  options.controller_db = path;
  GamepadOpenResult r = GamepadService::open(options);
  REQUIRE(r.service != nullptr);
  std::vector<std::string> messages;
  for (const Diagnostic& d : r.diagnostics) messages.push_back(format_diagnostic(d));
  REQUIRE(messages.size() == 4);
  CHECK(messages[0].rfind(path + ":4: error: unknown element 'jump' (SDL's names: a, b,", 0) == 0);
  CHECK(messages[1] == path + ":5: error: GUID 'not-a-guid' is not 32 hexadecimal digits");
  CHECK(messages[2] == path + ":6: error: element 'a:z9': the input must be bN, aN, aN~ or hN.M");
  CHECK(messages[3] ==
        path + ":8: error: expected GUID,name,mappings (SDL's game-controller format)");

  // The good line took: the same stick is now a game controller with the file's layout.
  VirtualPad vpad(generic_desc("Odd Stick"));
  vpad.button(1, true);
  vpad.axis(2, 32767);
  vpad.axis(0, 32767);
  const PadState* p = find_pad(r.service->poll(), vpad.id);
  REQUIRE(p != nullptr);
  CHECK(p->mapped);
  CHECK(p->name == "Odd Stick");  // the device's own name, not the mapping's
  CHECK(button(*p, PadButton::A));
  CHECK_FALSE(button(*p, PadButton::B));
  CHECK(axis(*p, PadAxis::LeftX) == 1.0);
  CHECK(axis(*p, PadAxis::LeftY) == -1.0);  // a0~: inverted
}

TEST_CASE("an unreadable controller database is an error of the file", "[gamepad]") {
  test::TempDir dir("snake-gamepad");
  GamepadOptions options;
  options.controller_db = dir.file("missing.txt");
  GamepadOpenResult r = GamepadService::open(options);
  REQUIRE(r.service != nullptr);
  REQUIRE(r.diagnostics.size() == 1);
  CHECK(format_diagnostic(r.diagnostics[0]) ==
        options.controller_db + ": error: cannot read the controller database");
}

TEST_CASE("a bad line in SDL_GAMECONTROLLERCONFIG is reported by its line", "[gamepad]") {
  ::setenv(
      "SDL_GAMECONTROLLERCONFIG",
      "03000000000000000000000000000000,Fine,a:b0,\n03000000000000000000000000000000,Bad,a:", 1);
  GamepadOpenResult r = GamepadService::open({});
  ::unsetenv("SDL_GAMECONTROLLERCONFIG");
  REQUIRE(r.service != nullptr);
  REQUIRE(r.diagnostics.size() == 1);
  CHECK(format_diagnostic(r.diagnostics[0]) ==
        "SDL_GAMECONTROLLERCONFIG:2: error: element 'a:': the input must be bN, aN, aN~ or hN.M");
}

TEST_CASE("the poll thread hands every sample to the callback and stops cleanly", "[gamepad]") {
  auto service = open_service();
  VirtualPad vpad(xbox_desc("Thread Pad"));
  vpad.button(static_cast<int>(PadButton::Start), true);
  std::mutex m;
  std::condition_variable cv;
  int samples = 0;
  int saw_start = 0;
  double last_now = -1.0;
  bool time_ran_back = false;
  REQUIRE(service->start([&](std::span<const PadState> pads, double now_s) {
    std::lock_guard lock(m);
    ++samples;
    if (now_s < last_now) time_ran_back = true;
    last_now = now_s;
    const PadState* p = find_pad(pads, vpad.id);
    if (p != nullptr && button(*p, PadButton::Start)) ++saw_start;
    cv.notify_all();
  }));
  CHECK(service->running());
  CHECK_FALSE(service->start({}));  // already running
  CHECK(service->poll().empty());   // the thread owns the polls now
  {
    std::unique_lock lock(m);
    // Generous: 5 polls at 100 Hz take 50 ms; a loaded machine is given 10 s.
    CHECK(cv.wait_for(lock, std::chrono::seconds(10), [&] { return saw_start >= 5; }));
  }
  service->stop();
  CHECK_FALSE(service->running());
  int after_stop = 0;
  {
    std::lock_guard lock(m);
    after_stop = samples;
    CHECK_FALSE(time_ran_back);
  }
  CHECK(service->poll_count() >= 5);
  CHECK(find_pad(service->poll(), vpad.id) != nullptr);  // direct polls again
  std::lock_guard lock(m);
  CHECK(samples == after_stop);  // nothing called back after stop()
}

TEST_CASE("rumble and LED requests reach the pads that have them and pass over the others",
          "[gamepad]") {
  auto service = open_service();
  FeedbackLog log;
  SDL_VirtualJoystickDesc with = xbox_desc("Rumble Pad");
  with.userdata = &log;
  with.Rumble = record_rumble;
  with.SetLED = record_led;
  VirtualPad able(with);
  VirtualPad plain(xbox_desc("Plain Pad"));  // no motor, no LED: SDL returns -1
  service->poll();

  service->request_rumble(0.5, std::chrono::milliseconds(200));
  service->request_rumble(0.25);  // weaker, before the poll: the stronger one stays
  service->request_led(10, 20, 30);
  CHECK(log.rumbles == 0);  // carried out by the poll, not by the request
  service->poll();
  CHECK(log.rumbles == 1);
  CHECK(log.low == 32768);
  CHECK(log.high == 32768);
  CHECK(log.leds == 1);
  CHECK(log.led == std::array<Uint8, 3>{10, 20, 30});
  GamepadFeedbackCounts c = service->feedback_counts();
  CHECK(c.rumble_done == 1);
  CHECK(c.rumble_unsupported == 1);
  CHECK(c.led_done == 1);
  CHECK(c.led_unsupported == 1);

  // Aimed at one pad: only that one; the other is not even asked.
  service->request_rumble(1.0, std::chrono::milliseconds(100), plain.id);
  service->poll();
  c = service->feedback_counts();
  CHECK(log.rumbles == 1);
  CHECK(c.rumble_unsupported == 2);
  CHECK(c.rumble_done == 1);

  // A pad plugged in later gets the LED colour of the moment.
  FeedbackLog late_log;
  SDL_VirtualJoystickDesc late_desc = xbox_desc("Late Pad");
  late_desc.userdata = &late_log;
  late_desc.SetLED = record_led;
  VirtualPad late(late_desc);
  service->poll();
  CHECK(late_log.leds == 1);
  CHECK(late_log.led == std::array<Uint8, 3>{10, 20, 30});

  // Nonsense strengths are clamped or ignored, never passed on.
  service->request_rumble(std::nan(""));
  service->poll();
  CHECK(service->feedback_counts().rumble_done == 1);
}

TEST_CASE("the joystick list (--list-joysticks) names each device with its GUID, mapping and power",
          "[gamepad]") {
  auto service = open_service();
  VirtualPad pad(xbox_desc("Listed Pad"));
  VirtualPad stick(generic_desc("Listed Stick"));
  const std::string text = service->list_joysticks();
  INFO(text);
  CHECK(text.find("instance " + std::to_string(pad.id) + "  \"Listed Pad\"  GUID " + pad.guid() +
                  "  mapped (game controller)  power unknown\n") != std::string::npos);
  CHECK(text.find("instance " + std::to_string(stick.id) + "  \"Listed Stick\"  GUID " +
                  stick.guid() + "  not mapped (raw indices)  power unknown\n") !=
        std::string::npos);
}
