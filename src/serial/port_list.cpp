// Lists the serial ports (for --list-ports): their USB details, which are Dynamixel adapters.
#include "snake/serial/port_list.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <libserialport.h>

#include "snake/serial/latency_timer.hpp"

namespace snake {

namespace {

std::string text_or_empty(const char* s) {
  return s != nullptr ? std::string(s) : std::string();
}

/// The USB adapters people drive Dynamixel servos through, by vendor:product. Sources: the FTDI
/// product ids are the Linux kernel's drivers/usb/serial/ftdi_sio_ids.h (FTDI_8U232AM_PID 0x6001,
/// FTDI_8U2232C_PID 0x6010, FTDI_4232H_PID 0x6011, FTDI_232H_PID 0x6014, FTDI_FTX_PID 0x6015);
/// the U2D2 is an FT232H (0403:6014: udev rules written for it, e.g. GELLO's "for U2D2 and
/// OpenRB-150 devices"), which is named "U2D2" only when its product string says so (many
/// report FTDI's default "USB <-> Serial Converter"); the OpenRB-150 is ROBOTIS 2f5d:2202 (udev
/// rules for it in LeRobot-style setups: idVendor 2f5d, idProduct 2202, product "OpenRB-150");
/// the OpenCR enumerates as ST's virtual COM port 0483:5740 (ROBOTIS-GIT/OpenCR
/// 99-opencr-cdc.rules), an id many other STM32 boards share, hence the hedged wording.
struct KnownAdapter {
  const char* usb_id;
  const char* kind;
};

const KnownAdapter kKnownAdapters[] = {
    {"0403:6001", "FTDI FT232R: usable for Dynamixel with a half-duplex converter"},
    {"0403:6010", "FTDI FT2232: usable for Dynamixel with a half-duplex converter"},
    {"0403:6011", "FTDI FT4232: usable for Dynamixel with a half-duplex converter"},
    {"0403:6014",
     "FTDI FT232H, the U2D2's chip: a U2D2, or usable for Dynamixel with a "
     "half-duplex converter"},
    {"0403:6015", "FTDI FT-X: usable for Dynamixel with a half-duplex converter"},
    {"2f5d:2202",
     "ROBOTIS OpenRB-150 (Dynamixel controller board): a USB-to-Dynamixel bridge "
     "only with pass-through firmware"},
    {"0483:5740",
     "STM32 virtual COM port, as on a ROBOTIS OpenCR: a USB-to-Dynamixel bridge "
     "only with its usb_to_dxl firmware"},
};

bool says_u2d2(const std::string& s) {
  return s.find("U2D2") != std::string::npos;
}

}  // namespace

std::vector<PortInfo> list_ports() {
  std::vector<PortInfo> ports;
  sp_port** list = nullptr;
  if (sp_list_ports(&list) != SP_OK || list == nullptr) return ports;
  for (sp_port** it = list; *it != nullptr; ++it) {
    sp_port* port = *it;
    PortInfo info;
    info.path = text_or_empty(sp_get_port_name(port));
    info.description = text_or_empty(sp_get_port_description(port));
    if (sp_get_port_transport(port) == SP_TRANSPORT_USB) {
      int vid = 0;
      int pid = 0;
      if (sp_get_port_usb_vid_pid(port, &vid, &pid) == SP_OK) {
        char id[16];
        std::snprintf(id, sizeof id, "%04x:%04x", static_cast<unsigned>(vid) & 0xFFFFU,
                      static_cast<unsigned>(pid) & 0xFFFFU);
        info.usb_id = id;
      }
      info.manufacturer = text_or_empty(sp_get_port_usb_manufacturer(port));
      info.product = text_or_empty(sp_get_port_usb_product(port));
      info.serial_number = text_or_empty(sp_get_port_usb_serial(port));
    }
    info.latency_timer_ms = ftdi_latency_timer_ms(info.path);
    ports.push_back(std::move(info));
  }
  sp_free_port_list(list);
  std::sort(ports.begin(), ports.end(),
            [](const PortInfo& a, const PortInfo& b) { return a.path < b.path; });
  return ports;
}

bool is_ftdi(const PortInfo& port) {
  return port.usb_id.starts_with("0403:");
}

std::optional<std::string> adapter_kind(const PortInfo& port) {
  if (port.usb_id == "0403:6014" && (says_u2d2(port.product) || says_u2d2(port.description))) {
    return "U2D2 (Dynamixel adapter)";
  }
  for (const KnownAdapter& a : kKnownAdapters) {
    if (port.usb_id == a.usb_id) return a.kind;
  }
  return std::nullopt;
}

std::vector<std::string> format_port_list(const std::vector<PortInfo>& ports,
                                          const std::string& sysfs_root) {
  std::vector<std::string> lines;
  if (ports.empty()) {
    lines.push_back(
        "no serial ports found (a servo emulator's pseudo-terminal is never listed: give its path "
        "or link directly)");
    return lines;
  }
  std::size_t width = 0;
  for (const PortInfo& p : ports) width = std::max(width, p.path.size());
  for (const PortInfo& p : ports) {
    std::string line = p.path + std::string(width - p.path.size() + 2, ' ');
    if (auto kind = adapter_kind(p)) line += *kind + " -- ";
    line += p.description.empty() ? "(no description)" : p.description;
    std::string details;
    const auto add = [&details](const std::string& label, const std::string& value) {
      if (value.empty()) return;
      if (!details.empty()) details += ", ";
      details += label + value;
    };
    add("usb ", p.usb_id);
    add("", p.manufacturer);
    add("serial ", p.serial_number);
    const std::optional<int> timer_ms =
        p.latency_timer_ms ? p.latency_timer_ms : ftdi_latency_timer_ms(p.path, sysfs_root);
    if (timer_ms) {
      add("latency timer ", std::to_string(*timer_ms) + " ms");
    } else if (is_ftdi(p)) {
      // An FTDI chip has a timer; without its file (another driver, no permission to /sys) the
      // operator should know it was not checked rather than read nothing into its absence.
      add("latency timer: ", "unknown");
    }
    if (!details.empty()) line += "  [" + details + "]";
    lines.push_back(std::move(line));
    if (timer_ms) {
      const std::string name = std::filesystem::path(p.path).filename().string();
      if (auto warning = latency_warning_for(name, *timer_ms, sysfs_root)) {
        lines.push_back("  warning: " + *warning);
      }
    }
  }
  return lines;
}

}  // namespace snake
