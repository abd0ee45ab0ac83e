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
  std::string product;        ///< USB product string, e.g. "U2D2"; may be empty
  std::string serial_number;  ///< USB serial number; may be empty
  /// FTDI latency timer (ftdi_latency_timer_ms); empty for adapters without one.
  std::optional<int> latency_timer_ms;
};

/// The serial ports libserialport finds, sorted by path. Pseudo-terminals are never listed. An
/// empty list when there are none or enumeration fails. Any thread may call it.
std::vector<PortInfo> list_ports();

/// What a port is when it is a USB adapter used for Dynamixel servos, known by its USB
/// vendor:product (and, for the U2D2, its product string): "U2D2 (Dynamixel adapter)", an FTDI
/// chip ("FTDI FT232R, usable for Dynamixel with a half-duplex converter"), a ROBOTIS board.
/// Nothing for any other port.
std::optional<std::string> adapter_kind(const PortInfo& port);

/// Whether the port is an FTDI chip (USB vendor 0403), whose driver has a latency timer.
bool is_ftdi(const PortInfo& port);

/// Text lines for --list-ports: one line per port (its path, what it is when it is a known
/// adapter, its description and USB details, and the latency timer of an FTDI chip or of any
/// adapter that has one), plus a latency-timer warning line under each adapter whose timer is
/// above 1 ms, or a single line saying that nothing was found. The timer is the port's
/// `latency_timer_ms`, or else the one under `sysfs_root` (ftdi_latency_timer_ms), which also
/// names the file in the warning's fix.
std::vector<std::string> format_port_list(const std::vector<PortInfo>& ports,
                                          const std::string& sysfs_root = "/sys");

}  // namespace snake
