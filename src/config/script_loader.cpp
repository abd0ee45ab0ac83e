#include "snake/config/script_loader.hpp"

#include <array>
#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "toml_reader.hpp"

namespace snake {
namespace {

using config::TableReader;

// Far beyond any run, so that only NaN and infinities fail the number check; negative times get
// their own message.
constexpr double kAnyTime = 1e9;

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

class ScriptReader {
 public:
  ScriptReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  std::optional<Script> read(const toml::table& doc) {
    Script script;
    TableReader r(doc, "the top level", path_, diags_);
    r.integer("schema", true, 1, 1);
    if (auto v = r.string("description", false)) script.description = *v;
    if (const toml::array* steps = r.table_array("step", true)) {
      std::size_t i = 0;
      for (const toml::node& node : *steps) read_step(*node.as_table(), ++i, script);
    }
    r.finish();
    if (!diags_.empty()) return std::nullopt;
    return script;
  }

 private:
  void read_step(const toml::table& t, std::size_t index, Script& script) {
    TableReader r(t, "[[step]] #" + std::to_string(index), path_, diags_);
    Script::Step step;

    const auto at = r.number("at_s", true, -kAnyTime, kAnyTime);
    if (at && *at < 0.0) {
      r.error_at(*t.get("at_s"), "'at_s' in " + r.context() + " must be 0 or more, not " +
                                     config::format_number(*at));
    } else if (at && previous_at_s_ && *at < *previous_at_s_) {
      r.error_at(*t.get("at_s"), "steps must be in time order: " + config::format_number(*at) +
                                     " s comes after " + config::format_number(*previous_at_s_) +
                                     " s");
    } else if (at) {
      previous_at_s_ = *at;
    }
    step.at_s = at.value_or(0.0);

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
    r.finish();

    // Arguments are only judged once they could be read, so one mistake gives one message.
    if (!action || (arg_nodes != nullptr && args.size() != arg_nodes->size())) return;
    std::string error;
    std::optional<Command> command = make_command(*action, args, error);
    const toml::node& action_node = *t.get("action");
    if (!command) {
      const bool known = find_action(*action).has_value();
      r.error_at(known && arg_nodes != nullptr ? *arg_nodes : action_node, error);
      return;
    }
    step.command = *command;
    step.line = config::position_of(arg_nodes != nullptr ? *arg_nodes : action_node).line;
    script.steps.push_back(step);
  }

  const std::string& path_;
  Diagnostics& diags_;
  std::optional<double> previous_at_s_;
};

}  // namespace

double Script::end_s() const {
  return steps.empty() ? 0.0 : steps.back().at_s;
}

Loaded<Script> load_script_text(std::string_view text, const std::string& path) {
  Loaded<Script> out;
  auto doc = config::parse_toml(text, path, out.diagnostics);
  if (!doc) return out;
  ScriptReader reader(path, out.diagnostics);
  out.value = reader.read(*doc);
  config::sort_by_position(out.diagnostics);
  return out;
}

Loaded<Script> load_script_file(const std::string& path) {
  Loaded<Script> out;
  auto text = config::read_text_file(path, out.diagnostics);
  if (!text) return out;
  return load_script_text(*text, path);
}

}  // namespace snake
