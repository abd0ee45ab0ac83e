#include "snake/config/script_loader.hpp"

#include <optional>
#include <string>

#include "command_reader.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

using config::TableReader;

// Far beyond any run, so that only NaN and infinities fail the number check; negative times get
// their own message.
constexpr double kAnyTime = 1e9;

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
    } else if (at && *at < previous_at_s_) {
      r.error_at(*t.get("at_s"), "steps must be in time order: " + config::format_number(*at) +
                                     " s comes after " + config::format_number(previous_at_s_) +
                                     " s");
    } else if (at) {
      previous_at_s_ = *at;
    }
    step.at_s = at.value_or(0.0);

    const std::optional<config::CommandRead> command = config::read_command(r);
    r.finish();
    if (!command) return;
    step.command = command->command;
    step.line = command->line;
    script.steps.push_back(step);
  }

  const std::string& path_;
  Diagnostics& diags_;
  // Times below 0 are refused above, so 0 works as "no step yet".
  double previous_at_s_ = 0.0;
};

}  // namespace

double Script::end_s() const {
  return steps.empty() ? 0.0 : steps.back().at_s;
}

Loaded<Script> load_script_text(std::string_view text, const std::string& path) {
  return config::load_text_with<Script, ScriptReader>(text, path);
}

Loaded<Script> load_script_file(const std::string& path) {
  return config::load_file_with<Script>(path, load_script_text);
}

}  // namespace snake
