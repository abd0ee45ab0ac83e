#pragma once

#include <optional>
#include <string>
#include <vector>

namespace snake {

/// One serial port the system knows, for `snake-console --list-ports`.
struct PortInfo {
  std::string path;           ///< e.g. "/dev/ttyUSB0"
  std::string description;    ///< libserialport's description, e.g. "FT232R USB UART"
  std::string usb_id;         ///< USB vendor:product as "0403:6014"; empty when not USB
  std::string manufacturer;   ///< USB manufacturer string; may be empty
  std::string serial_number;  ///< USB serial number; may be empty
  /// FTDI latency timer (ftdi_latency_timer_ms); empty for adapters without one.
  std::optional<int> latency_timer_ms;
};

/// The serial ports libserialport finds, sorted by path. Pseudo-terminals are never listed. An
/// empty list when there are none or enumeration fails. Any thread may call it.
std::vector<PortInfo> list_ports();

/// Text lines for --list-ports: one line per port, plus a latency-timer warning line under each
/// adapter whose timer is above 1 ms, or a single line saying that nothing was found.
std::vector<std::string> format_port_list(const std::vector<PortInfo>& ports,
                                          const std::string& sysfs_root = "/sys");

}  // namespace snake
