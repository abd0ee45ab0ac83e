// Reads the user's config.toml (the machine's default robot, port, keymap...), every problem
// located.
#include "snake/config/user_config.hpp"

#include <filesystem>

#include "bus_reader.hpp"
#include "toml_reader.hpp"

namespace snake {

namespace {

using config::TableReader;

class UserConfigReader {
 public:
  UserConfigReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  std::optional<UserConfig> read(const toml::table& doc) {
    UserConfig c;
    c.path = path_;
    TableReader r(doc, "the top level", path_, diags_);
    r.integer("schema", false, 1, 1);
    c.robot = name_or_path(r, "robot");
    c.keymap = name_or_path(r, "keymap");
    c.recording_folder = name_or_path(r, "recording_folder");
    // Relative to what? The folder a run starts in changes; the recordings' should not.
    if (c.recording_folder && c.recording_folder->value.front() != '/' &&
        c.recording_folder->value.rfind("~/", 0) != 0 && c.recording_folder->value != "~") {
      r.error_at(*doc.get("recording_folder"),
                 "'recording_folder' must be an absolute path or start with ~/ (the home "
                 "folder), e.g. \"~/snake-runs\"");
      c.recording_folder.reset();
    }
    if (auto v = config::read_baud(r, false)) c.baud = at(r, "baud", *v);
    if (auto v = r.number("rate_hz", false, 1.0, 1000.0)) c.rate_hz = at(r, "rate_hz", *v);
    c.ports = ports(r);
    r.finish();
    if (!diags_.empty()) return std::nullopt;
    return c;
  }

 private:
  template <class T>
  static ConfigValue<T> at(const TableReader& r, std::string_view key, T value) {
    const config::Position p = r.position(key);
    return {std::move(value), p.line, p.column};
  }

  std::optional<ConfigValue<std::string>> name_or_path(TableReader& r, std::string_view key) {
    auto v = r.string(key, false);
    if (!v) return std::nullopt;
    if (v->empty()) {
      std::string message = "'";  // appended: g++ 12 warns falsely on "'" + std::string
      message.append(key).append("' is empty");
      r.error_at(*r.table_node().get(key), std::move(message));
      return std::nullopt;
    }
    return at(r, key, *v);
  }

  /// `port = "/dev/ttyUSB0"`, or one per bus: `port = ["/dev/ttyUSB0", "/dev/ttyUSB1"]`.
  std::optional<ConfigValue<std::vector<std::string>>> ports(TableReader& r) {
    r.allow("port");
    const toml::node* node = r.table_node().get("port");
    if (node == nullptr) return std::nullopt;
    std::vector<std::string> out;
    auto take = [&](const toml::node& n) {
      const auto* s = n.as_string();
      if (s == nullptr) {
        r.error_at(n, std::string("'port' must be a serial port's path (a string), or an array "
                                  "of them, one per bus; this is ") +
                          config::type_name(n));
        return;
      }
      if (s->get().empty()) {
        r.error_at(n, "'port' is empty: name a serial port, e.g. \"/dev/ttyUSB0\"");
        return;
      }
      out.push_back(s->get());
    };
    if (const toml::array* list = node->as_array()) {
      if (list->empty()) r.error_at(*node, "'port' is an empty array: name at least one port");
      for (const toml::node& n : *list) take(n);
    } else {
      take(*node);
    }
    if (out.empty()) return std::nullopt;
    return at(r, "port", std::move(out));
  }

  const std::string& path_;
  Diagnostics& diags_;
};

}  // namespace

Loaded<UserConfig> load_user_config_text(std::string_view text, const std::string& path) {
  return config::load_text_with<UserConfig, UserConfigReader>(text, path);
}

Loaded<UserConfig> load_user_config_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    Loaded<UserConfig> none;
    none.value = UserConfig{};
    return none;
  }
  return config::load_file_with<UserConfig>(path, load_user_config_text);
}

}  // namespace snake
