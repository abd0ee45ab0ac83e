#pragma once

#include <optional>
#include <string>

namespace snake {

/// The FTDI latency timer, in milliseconds, of the USB serial adapter behind `path`
/// (/dev/ttyUSB0 or any link to it): SYSFS_ROOT/bus/usb-serial/devices/<ttyUSBn>/latency_timer.
/// Empty when there is no such file (not a usb-serial adapter, a pseudo-terminal) or it does not
/// hold a number. `sysfs_root` exists so tests can point at a fake tree. Any thread may call it.
std::optional<int> ftdi_latency_timer_ms(const std::string& path,
                                         const std::string& sysfs_root = "/sys");

/// The operator warning for a latency timer above 1 ms, e.g. "USB latency timer of ttyUSB0 is
/// 16 ms (caps the loop near 60 Hz); fix: echo 1 | sudo tee
/// /sys/bus/usb-serial/devices/ttyUSB0/latency_timer". Empty when the timer is 1 ms or unknown.
std::optional<std::string> latency_warning(const std::string& path,
                                           const std::string& sysfs_root = "/sys");

/// The same warning from known values (`tty_name` like "ttyUSB0"); empty when `ms` <= 1.
std::optional<std::string> latency_warning_for(const std::string& tty_name, int ms,
                                               const std::string& sysfs_root = "/sys");

}  // namespace snake
