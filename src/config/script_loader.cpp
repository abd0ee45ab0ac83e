// Scripts: loads timed operator actions strictly, and checks them against a gait library.

#include "snake/config/script_loader.hpp"

#include <algorithm>
#include <optional>
#include <string>

#include "command_reader.hpp"
#include "snake/core/did_you_mean.hpp"
#include "snake/gait/gait_params.hpp"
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
    step.column = command->column;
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

Diagnostics check_script_against(const Script& script, const GaitLibrary& gaits,
                                 const std::string& path) {
  // Every parameter path of the library with the widest range any gait gives it.
  struct Known {
    std::string path;
    double min;
    double max;
  };
  std::vector<Known> params;
  for (GaitSpec gait : gaits.gaits) {
    for (const ParamRef& p : gait_params(gait)) {
      auto it = std::find_if(params.begin(), params.end(),
                             [&](const Known& k) { return k.path == p.path; });
      if (it == params.end()) {
        params.push_back({p.path, p.range.min, p.range.max});
      } else {
        it->min = std::min(it->min, p.range.min);
        it->max = std::max(it->max, p.range.max);
      }
    }
  }
  std::vector<std::string> param_paths;
  for (const Known& k : params) param_paths.push_back(k.path);
  const std::vector<std::string> gait_names = gaits.names();

  Diagnostics out;
  for (const Script::Step& step : script.steps) {
    const Command& c = step.command;
    const std::string text(c.text_view());
    auto problem = [&](std::string message, const std::vector<std::string>& candidates) {
      if (auto s = did_you_mean(text, candidates)) message += " (did you mean '" + *s + "'?)";
      out.push_back({path, step.line, step.column, std::move(message)});
    };
    if (c.action == ActionId::GaitSelect && gaits.find(text) == nullptr) {
      problem("no gait named '" + text + "'", gait_names);
    }
    if (c.action != ActionId::GaitSet && c.action != ActionId::GaitIncrease &&
        c.action != ActionId::GaitDecrease) {
      continue;
    }
    const auto known =
        std::find_if(params.begin(), params.end(), [&](const Known& k) { return k.path == text; });
    if (known == params.end()) {
      problem("no gait has a parameter '" + text + "'", param_paths);
      continue;
    }
    // NaN fails both comparisons, so it is refused here too (the loader refuses it first).
    if (c.action == ActionId::GaitSet && !(c.value >= known->min && c.value <= known->max)) {
      out.push_back({path, step.line, step.column,
                     "'gait.set " + text + "' value " + config::format_number(c.value) +
                         " is outside [" + config::format_number(known->min) + ", " +
                         config::format_number(known->max) +
                         "], the widest range a gait gives it"});
    }
  }
  return out;
}

Loaded<Script> load_script_text(std::string_view text, const std::string& path) {
  return config::load_text_with<Script, ScriptReader>(text, path);
}

Loaded<Script> load_script_file(const std::string& path) {
  return config::load_file_with<Script>(path, load_script_text);
}

}  // namespace snake
