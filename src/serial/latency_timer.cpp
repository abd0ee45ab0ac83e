// The USB serial adapter's latency timer: read, checked and (when asked) set.
#include "snake/serial/latency_timer.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

namespace snake {

namespace {

/// "ttyUSB0" for /dev/ttyUSB0 and for any symlink to it (/dev/serial/by-id/...). A path that
/// does not resolve (no such device here, as in tests against a fake tree) is taken by its name.
std::string tty_name_of(const std::string& path) {
  std::unique_ptr<char, decltype(&std::free)> real(::realpath(path.c_str(), nullptr), &std::free);
  const std::filesystem::path p =
      real ? std::filesystem::path(real.get()) : std::filesystem::path(path);
  return p.filename().string();
}

std::string latency_file(const std::string& sysfs_root, const std::string& tty_name) {
  return sysfs_root + "/bus/usb-serial/devices/" + tty_name + "/latency_timer";
}

/// A read-per-cycle loop waits up to one latency period for each reply.
long loop_cap_hz(int ms) {
  const double hz = 1000.0 / ms;
  // Round like a person would say it: "near 60 Hz" for 62.5, but "near 4 Hz" for 3.9.
  return hz >= 20.0 ? std::lround(hz / 10.0) * 10 : std::lround(hz);
}

}  // namespace

std::optional<int> ftdi_latency_timer_ms(const std::string& path, const std::string& sysfs_root) {
  const std::string name = tty_name_of(path);
  if (name.empty()) return std::nullopt;
  std::ifstream in(latency_file(sysfs_root, name));
  if (!in) return std::nullopt;
  std::string text;
  std::getline(in, text);
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return std::nullopt;
  const char* begin = text.data() + first;
  const char* end = text.data() + text.size();
  int ms = 0;
  const auto [rest, ec] = std::from_chars(begin, end, ms);
  if (ec != std::errc() || ms < 0) return std::nullopt;
  for (const char* c = rest; c != end; ++c) {
    if (*c != ' ' && *c != '\t' && *c != '\r') return std::nullopt;
  }
  return ms;
}

std::optional<std::string> latency_warning_for(const std::string& tty_name, int ms,
                                               const std::string& sysfs_root) {
  if (ms <= 1) return std::nullopt;
  std::ostringstream out;
  out << "USB latency timer of " << tty_name << " is " << ms << " ms (caps the loop near "
      << loop_cap_hz(ms) << " Hz); fix: echo 1 | sudo tee " << latency_file(sysfs_root, tty_name);
  return out.str();
}

std::optional<std::string> latency_warning(const std::string& path, const std::string& sysfs_root) {
  const auto ms = ftdi_latency_timer_ms(path, sysfs_root);
  if (!ms) return std::nullopt;
  return latency_warning_for(tty_name_of(path), *ms, sysfs_root);
}

}  // namespace snake
