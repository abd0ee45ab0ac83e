// Reads a robot profile's bus or buses into RobotModel::buses, every problem located.
#include "bus_reader.hpp"

#include <charconv>
#include <map>
#include <vector>

namespace snake::config {
namespace {

const std::vector<std::string> kBaudRates = {"9600",    "57600",   "115200",  "1000000",
                                             "2000000", "3000000", "4000000", "4500000"};

bool baud_supported(std::int64_t baud) {
  const std::string b = std::to_string(baud);
  for (const std::string& s : kBaudRates) {
    if (s == b) return true;
  }
  return false;
}

/// "1.0", "2.0": protocols are written with their decimal.
std::string protocol_text(double v) {
  std::string s = format_number(v);
  if (s.find('.') == std::string::npos) s += ".0";
  return s;
}

/// `protocol`: 1.0 or 2.0, and the one the servo model speaks (one model per robot, so every bus
/// speaks the same). Absent and not required: 2.0, which must then be the model's too.
std::optional<double> read_protocol(TableReader& r, bool required,
                                    const std::optional<ServoModelInfo>& servo) {
  const toml::node* node = r.table_node().get("protocol");
  if (node != nullptr && node->is_number()) {
    const double d = node->value<double>().value_or(0.0);
    if (d != 1.0 && d != 2.0) {
      r.allow("protocol");
      r.error_at(*node, "'protocol' in " + r.context() + " is " + format_number(d) +
                            "; Dynamixel servos speak protocol 1.0 or 2.0");
      return std::nullopt;
    }
  }
  const auto v = r.number("protocol", required, 1.0, 2.0);
  if (node == nullptr && !required) {
    if (servo && servo->protocol_version != 2.0) {
      r.error("missing key 'protocol' in " + r.context() + ": it defaults to 2.0, but the " +
              std::string(servo->name) + " speaks protocol " +
              protocol_text(servo->protocol_version));
      return std::nullopt;
    }
    return 2.0;
  }
  if (v && servo && servo->protocol_version != *v) {
    r.error_at(*node, "'protocol' in " + r.context() + " is " + protocol_text(*v) + ", but the " +
                          std::string(servo->name) + " speaks protocol " +
                          protocol_text(servo->protocol_version));
    return std::nullopt;
  }
  return v;
}

/// `port`, when given, names a device: an empty one is a mistake, not "use --port".
std::optional<std::string> read_port(TableReader& r, bool required) {
  auto port = r.string("port", required);
  if (port && port->empty()) {
    r.error_at(*r.table_node().get("port"),
               "'port' in " + r.context() +
                   " is empty: name the serial port, e.g. \"/dev/ttyUSB0\"" +
                   (required ? "" : ", or leave the key out to use --port"));
    return std::nullopt;
  }
  return port;
}

/// Parses "a-b" (decimal digits either side of one '-') into a and b.
bool parse_range(std::string_view s, std::size_t& first, std::size_t& last) {
  const auto dash = s.find('-');
  if (dash == std::string_view::npos || dash == 0 || dash + 1 == s.size()) return false;
  const auto whole = [](std::string_view part, std::size_t& out) {
    const char* end = part.data() + part.size();
    const auto [rest, ec] = std::from_chars(part.data(), end, out);
    return ec == std::errc() && rest == end;
  };
  return whole(s.substr(0, dash), first) && whole(s.substr(dash + 1), last);
}

/// The servo id written for module `m`, when it was read (an id in error takes part in no
/// duplicate check: its own error says enough).
std::optional<std::int64_t> written_id(const RobotModel& robot, const toml::array* module_tables,
                                       std::size_t m) {
  if (module_tables == nullptr) return robot.modules[m].servo_id;
  const toml::table* t = m < module_tables->size() ? (*module_tables)[m].as_table() : nullptr;
  const toml::node* id = t != nullptr ? t->get("id") : nullptr;
  const auto v = id != nullptr ? id->value_exact<std::int64_t>() : std::nullopt;
  if (!v || *v < 0 || *v > 252) return std::nullopt;
  return v;
}

/// Where module `m` is written: its id, else its table, else the top level.
const toml::node& module_node(const toml::array* module_tables, std::size_t m,
                              const toml::node& fallback) {
  if (module_tables == nullptr || m >= module_tables->size()) return fallback;
  const toml::table* t = (*module_tables)[m].as_table();
  if (t == nullptr) return fallback;
  if (const toml::node* id = t->get("id")) return *id;
  return *t;
}

/// Servo ids are addresses on one wire, so they are unique within a bus; two buses are two
/// wires, so they may reuse ids (a 32-module snake on two ports can number both halves 1..16).
void check_ids(TableReader& root, const RobotModel& robot, const toml::array* module_tables,
               const std::vector<BusSpec>& buses) {
  for (std::size_t b = 0; b < buses.size(); ++b) {
    std::map<std::int64_t, std::size_t> first_with_id;
    for (std::size_t m : buses[b].modules) {
      const auto id = written_id(robot, module_tables, m);
      if (!id) continue;
      auto [it, inserted] = first_with_id.emplace(*id, m);
      if (inserted) continue;
      std::string message = "duplicate servo id " + std::to_string(*id) + " in module " +
                            std::to_string(m) + " (already used by module " +
                            std::to_string(it->second);
      if (buses.size() > 1) message += ", on the same bus [[bus]] #" + std::to_string(b);
      root.error_at(module_node(module_tables, m, root.table_node()), message + ")");
    }
  }
}

/// A module a bus lists, and the entry that lists it (for locating a module listed twice).
struct Listed {
  std::size_t module;
  const toml::node* entry;
};

/// One module entry of a [[bus]]'s `modules`: an index or an "a-b" range, appended to `out`;
/// false when it is in error.
bool read_module_entry(TableReader& r, const toml::node& entry, std::size_t module_count,
                       std::vector<Listed>& out) {
  const std::string where = "'modules' in " + r.context();
  std::size_t first = 0;
  std::size_t last = 0;
  if (auto i = entry.value_exact<std::int64_t>()) {
    if (*i < 0) {
      r.error_at(entry, where + " lists module " + std::to_string(*i) +
                            "; module indices start at 0 (the head)");
      return false;
    }
    first = last = static_cast<std::size_t>(*i);
  } else if (auto s = entry.value_exact<std::string>()) {
    if (!parse_range(*s, first, last)) {
      r.error_at(entry, where + ": \"" + *s +
                            "\" is not a module index range such as \"0-15\" (first-last, both "
                            "included)");
      return false;
    }
    if (first > last) {
      r.error_at(entry, where + ": the range \"" + *s + "\" runs backwards (write \"" +
                            std::to_string(last) + "-" + std::to_string(first) + "\")");
      return false;
    }
  } else {
    r.error_at(entry, where + " lists " +
                          (entry.is_floating_point() ? "a floating-point number"
                                                     : std::string(type_name(entry))) +
                          "; module indices are integers (0 = head) or ranges such as \"0-15\"");
    return false;
  }
  if (last >= module_count) {
    r.error_at(entry, where + " lists module " + std::to_string(last) + ", but the profile has " +
                          (module_count == 0 ? std::string("no modules")
                                             : std::to_string(module_count) + " modules (0 to " +
                                                   std::to_string(module_count - 1) + ")"));
    return false;
  }
  for (std::size_t m = first; m <= last; ++m) out.push_back({m, &entry});
  return true;
}

/// `[[bus]]`: each names its port, baud, protocol and modules; every module on exactly one.
void read_bus_array(TableReader& root, const toml::array& tables, RobotModel& robot,
                    const toml::array* module_tables, const std::optional<ServoModelInfo>& servo,
                    Diagnostics& diags, const std::string& path) {
  const std::size_t n = robot.modules.size();
  std::vector<std::optional<std::size_t>> bus_of(n);
  std::map<std::string, std::size_t> bus_on_port;
  bool every_list_read = true;
  std::vector<BusSpec> buses;
  for (std::size_t b = 0; b < tables.size(); ++b) {
    const toml::table& t = *tables[b].as_table();
    TableReader r(t, "[[bus]] #" + std::to_string(b), path, diags);
    BusSpec bus;
    if (auto port = read_port(r, tables.size() > 1)) {
      auto [it, inserted] = bus_on_port.emplace(*port, b);
      if (!inserted) {
        r.error_at(*t.get("port"), "'port' in " + r.context() + " is \"" + *port +
                                       "\", the port of [[bus]] #" + std::to_string(it->second) +
                                       " already: each bus is its own serial port");
      }
      bus.port = *port;
    }
    if (auto v = read_protocol(r, false, servo)) bus.protocol_version = *v;
    if (auto v = read_baud(r)) bus.baud = *v;
    const toml::array* list = r.array("modules", true);
    if (list == nullptr) every_list_read = false;
    std::vector<Listed> listed;
    if (list != nullptr) {
      for (const toml::node& entry : *list) {
        if (!read_module_entry(r, entry, n, listed)) every_list_read = false;
      }
    }
    for (const auto& [m, entry] : listed) {
      if (bus_of[m] == b) {
        r.error_at(*entry,
                   "'modules' in " + r.context() + " lists module " + std::to_string(m) + " twice");
      } else if (bus_of[m]) {
        r.error_at(*entry, "module " + std::to_string(m) + " is on [[bus]] #" +
                               std::to_string(*bus_of[m]) + " and on " + r.context() +
                               ": a module is on exactly one bus");
      } else {
        bus_of[m] = b;
        bus.modules.push_back(m);
      }
    }
    r.finish();
    buses.push_back(std::move(bus));
  }
  // A list (or an entry) in error would make its modules look forgotten: its own error says
  // enough.
  if (every_list_read) {
    for (std::size_t m = 0; m < n; ++m) {
      if (bus_of[m]) continue;
      const auto id = written_id(robot, module_tables, m);
      root.error_at(module_node(module_tables, m, tables),
                    "module " + std::to_string(m) +
                        (id ? " (servo id " + std::to_string(*id) + ")" : std::string()) +
                        " is on no bus: add it to the 'modules' of a [[bus]]");
    }
  }
  check_ids(root, robot, module_tables, buses);
  robot.buses = std::move(buses);
}

/// One bus of every module (a profile's single [bus] table, or a profile whose bus is in error).
BusSpec every_module_bus(const RobotModel& robot) {
  BusSpec bus;
  bus.baud = robot.baud;
  bus.protocol_version = robot.protocol_version;
  for (std::size_t m = 0; m < robot.modules.size(); ++m) bus.modules.push_back(m);
  return bus;
}

}  // namespace

std::optional<int> read_baud(TableReader& r, bool required) {
  const auto v = r.integer("baud", required, 9600, 4500000);
  if (!v) return std::nullopt;
  if (!baud_supported(*v)) {
    r.error_at(*r.table_node().get("baud"),
               "'baud' in " + r.context() + " is " + std::to_string(*v) +
                   "; Dynamixel X-series support 9600, 57600, 115200, 1000000, 2000000, 3000000, "
                   "4000000, 4500000");
    return std::nullopt;
  }
  return static_cast<int>(*v);
}

void read_buses(TableReader& root, RobotModel& robot, const toml::array* module_tables,
                const std::optional<ServoModelInfo>& servo, Diagnostics& diags,
                const std::string& path) {
  const toml::node* node = root.table_node().get("bus");
  if (node == nullptr || node->is_table()) {
    const toml::table* t = root.table("bus", true);  // reports a missing bus
    BusSpec bus = every_module_bus(robot);
    if (t != nullptr) {
      TableReader r(*t, "[bus]", path, diags);
      if (auto v = read_protocol(r, true, servo)) bus.protocol_version = *v;
      if (auto v = read_baud(r)) bus.baud = *v;
      if (auto port = read_port(r, false)) bus.port = *port;
      r.finish();
    }
    check_ids(root, robot, module_tables, {bus});
    if (t != nullptr) robot.buses = {bus};
  } else if (node->is_array_of_tables() && !node->as_array()->empty()) {
    root.allow("bus");
    read_bus_array(root, *node->as_array(), robot, module_tables, servo, diags, path);
  } else {
    root.allow("bus");
    root.error_at(*node, std::string("'bus' in the top level must be one [bus] table or [[bus]] "
                                     "tables, not ") +
                             (node->is_array() && node->as_array()->empty() ? "an empty array"
                                                                            : type_name(*node)));
    check_ids(root, robot, module_tables, {every_module_bus(robot)});
  }
  if (!robot.buses.empty()) {
    robot.baud = robot.buses.front().baud;
    robot.protocol_version = robot.buses.front().protocol_version;
  }
}

}  // namespace snake::config
