// Lists the serial ports (for --list-ports), with their USB details.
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
    if (p.latency_timer_ms) add("latency timer ", std::to_string(*p.latency_timer_ms) + " ms");
    if (!details.empty()) line += "  [" + details + "]";
    lines.push_back(std::move(line));
    if (p.latency_timer_ms) {
      const std::string name = std::filesystem::path(p.path).filename().string();
      if (auto warning = latency_warning_for(name, *p.latency_timer_ms, sysfs_root)) {
        lines.push_back("  warning: " + *warning);
      }
    }
  }
  return lines;
}

}  // namespace snake
