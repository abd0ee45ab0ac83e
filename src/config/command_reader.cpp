// The action and args keys that scripts and keymaps share, read into a command.

#include "command_reader.hpp"

#include <array>
#include <charconv>
#include <cstdint>
#include <vector>

namespace snake::config {
namespace {

/// One `args` entry as make_command reads it: strings as written, numbers as the shortest text
/// that reads back as the same value (35, 35.5).
std::optional<std::string> argument_text(const toml::node& node) {
  if (auto s = node.value_exact<std::string>()) return s;
  if (auto i = node.value_exact<std::int64_t>()) return std::to_string(*i);
  if (auto f = node.value_exact<double>()) {
    std::array<char, 32> buf{};
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), *f);
    if (ec == std::errc{}) return std::string(buf.data(), end);
  }
  return std::nullopt;
}

const char* kind_of(const toml::node& node) {
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  if (node.is_boolean()) return "a boolean";
  return "a date or time";
}

}  // namespace

std::optional<CommandRead> read_command(TableReader& r) {
  const auto action = r.string("action", true);
  std::vector<std::string> args;
  const toml::array* arg_nodes = r.array("args", false);
  if (arg_nodes != nullptr) {
    for (const toml::node& n : *arg_nodes) {
      if (auto text = argument_text(n)) {
        args.push_back(std::move(*text));
        continue;
      }
      r.error_at(n, "'args' in " + r.context() + " holds strings and numbers, not " + kind_of(n));
    }
  }

  // Arguments are only judged once they could be read, so one mistake gives one message.
  if (!action || (arg_nodes != nullptr && args.size() != arg_nodes->size())) return std::nullopt;
  std::string error;
  std::optional<Command> command = make_command(*action, args, error);
  const toml::node& action_node = *r.table_node().get("action");
  if (!command) {
    const bool known = find_action(*action).has_value();
    r.error_at(known && arg_nodes != nullptr ? *arg_nodes : action_node, error);
    return std::nullopt;
  }
  const Position at = position_of(arg_nodes != nullptr ? *arg_nodes : action_node);
  CommandRead out{*command, *action, at.line, at.column};
  for (const std::string& a : args) out.text.append(" ").append(a);
  return out;
}

}  // namespace snake::config
