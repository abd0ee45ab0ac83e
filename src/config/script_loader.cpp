// Scripts: loads timed operator actions strictly, and checks them against the run they drive.

#include "snake/config/script_loader.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "command_reader.hpp"
#include "run_checks.hpp"
#include "snake/core/did_you_mean.hpp"
#include "snake/gait/gait_params.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

using config::TableReader;

constexpr std::string_view kGaitSave = "gait.save";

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

    // An action only the console can do is refused by name, before it is read: gait.save has
    // a message of its own even where this build's action table lacks it.
    const toml::node* action = t.get("action");
    const std::optional<std::string> name =
        action != nullptr ? action->value_exact<std::string>() : std::nullopt;
    if (name && console_only_action(*name)) {
      r.error_at(*action, "'" + *name + "' is the console's own action: a script cannot use it (" +
                              (*name == kGaitSave ? "save a tuned gait from the console"
                                                  : "it changes only what the screen shows") +
                              ")");
      r.allow("action");
      r.allow("args");
      r.finish();
      return;
    }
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

bool console_only_action(std::string_view action) {
  if (action == kGaitSave) return true;
  const std::optional<ActionId> id = find_action(action);
  return id && is_ui_action(*id);
}

namespace config {

std::vector<ParamFact> param_facts(const GaitSpec& gait) {
  // gait_params() hands out pointers into the spec it is given, so it gets a copy.
  GaitSpec copy = gait;
  std::vector<ParamFact> out;
  for (const ParamRef& p : gait_params(copy)) out.push_back({p.path, p.range});
  return out;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const std::optional<std::string> s = did_you_mean(word, candidates);
  return s ? " (did you mean '" + *s + "'?)" : std::string();
}

namespace {

/// "1-16", "1-4, 7, 9-10": a robot's ids, ascending, runs joined.
std::string id_ranges(const RobotModel& robot) {
  std::vector<int> ids;
  for (const ModuleSpec& m : robot.modules) ids.push_back(m.servo_id);
  std::sort(ids.begin(), ids.end());
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(ids[i]);
    if (j > i) out.append(1, '-').append(std::to_string(ids[j]));
    i = j + 1;
  }
  return out;
}

}  // namespace

std::optional<std::string> servo_problem(const Command& command, const RobotModel* robot,
                                         bool need_id) {
  const ActionInfo& info = action_info(command.action);
  if (!info.name.starts_with("servo.")) return std::nullopt;
  const std::string name(info.name);
  if (command.servo_id < 0) {
    if (!need_id) return std::nullopt;
    return "'" + name + "' needs a servo ID in a script (only the console has a selected servo)";
  }
  if (robot == nullptr) return std::nullopt;
  for (const ModuleSpec& m : robot->modules) {
    if (m.servo_id == command.servo_id) return std::nullopt;
  }
  const std::string id = std::to_string(command.servo_id);
  return "'" + name + " " + id + "': robot '" + robot->name + "' has no servo with id " + id +
         " (its ids: " + id_ranges(*robot) + ")";
}

}  // namespace config

namespace {

/// The motion source in effect while a script's steps are checked, and how it came to be.
/// Sources are numbered as the control loop numbers them: the gaits, then the sequences, then
/// the run's other sources (RunTarget::more_sources).
struct GaitInEffect {
  std::optional<std::size_t> index;  ///< none: unknown (a gait.select that named nothing)
  std::string how;                   ///< "selected at line 7", "selected by --gait"
};

std::size_t source_count(const GaitLibrary& gaits) {
  return gaits.gaits.size() + gaits.sequences.size();
}

std::optional<std::size_t> source_index(const GaitLibrary& gaits, std::string_view name,
                                        const std::vector<std::string>& more) {
  if (const GaitSpec* g = gaits.find(name)) return static_cast<std::size_t>(g - gaits.gaits.data());
  if (const SequenceSpec* q = gaits.find_sequence(name)) {
    return gaits.gaits.size() + static_cast<std::size_t>(q - gaits.sequences.data());
  }
  for (std::size_t k = 0; k < more.size(); ++k) {
    if (more[k] == name) return source_count(gaits) + k;
  }
  return std::nullopt;
}

const std::string& source_name(const GaitLibrary& gaits, std::size_t i,
                               const std::vector<std::string>& more) {
  if (i >= source_count(gaits)) return more[i - source_count(gaits)];
  return i < gaits.gaits.size() ? gaits.gaits[i].name
                                : gaits.sequences[i - gaits.gaits.size()].name;
}

/// The gait a run starts with. ControlCore picks the same: 'sidewinding' when the library has
/// it, else the first.
GaitInEffect first_gait(const GaitLibrary& gaits, const std::string& wanted,
                        const std::vector<std::string>& more, Diagnostics& out,
                        const std::string& path) {
  if (!wanted.empty()) {
    const std::optional<std::size_t> i = source_index(gaits, wanted, more);
    if (!i) {
      out.push_back({path, 0, 0,
                     "the run's first gait '" + wanted + "' (--gait) is not in the gait folder" +
                         config::suggestion(wanted, gaits.names())});
    }
    return {i, "selected by --gait"};
  }
  if (source_count(gaits) == 0) return {std::nullopt, ""};
  return {source_index(gaits, "sidewinding", more).value_or(0), "the run's first gait"};
}

}  // namespace

Diagnostics check_script_against(const Script& script, const RunTarget& target,
                                 const std::string& path,
                                 const std::vector<std::string>& more_sources) {
  Diagnostics out;
  auto problem = [&](const Script::Step& step, std::string message) {
    out.push_back({path, step.line, step.column, std::move(message)});
  };
  std::vector<std::vector<config::ParamFact>> params;
  GaitInEffect gait;
  if (target.gaits != nullptr) {
    for (const GaitSpec& g : target.gaits->gaits) params.push_back(config::param_facts(g));
    for (const SequenceSpec& q : target.gaits->sequences) {
      std::vector<config::ParamFact>& own = params.emplace_back();
      for (const SequenceParam& p : q.params) own.push_back({p.name, p.range});
    }
    for (std::size_t k = 0; k < more_sources.size(); ++k) params.emplace_back();
    gait = first_gait(*target.gaits, target.first_gait, more_sources, out, path);
  }

  for (const Script::Step& step : script.steps) {
    const Command& c = step.command;
    if (auto servo = config::servo_problem(c, target.robot, true)) problem(step, *servo);
    if (target.gaits == nullptr) continue;
    const GaitLibrary& gaits = *target.gaits;
    const std::vector<std::string>& more = more_sources;
    const std::size_t library = source_count(gaits);
    const std::string text(c.text_view());
    const std::string line = std::to_string(step.line);
    switch (c.action) {
      case ActionId::GaitSelect:
        if (const std::optional<std::size_t> i = source_index(gaits, text, more)) {
          gait = {*i, "selected at line " + line};
        } else {
          problem(step, "no gait named '" + text + "'" + config::suggestion(text, gaits.names()));
          gait = {};
        }
        continue;
      case ActionId::GaitNext:
      case ActionId::GaitPrev:
        if (gait.index) {
          // As the loop steps: within the kind in effect (the gaits, the sequences, or the
          // run's other sources).
          const bool on_gait = *gait.index < gaits.gaits.size();
          const bool on_more = *gait.index >= library;
          const std::size_t first = on_gait ? 0 : on_more ? library : gaits.gaits.size();
          const std::size_t n = on_gait   ? gaits.gaits.size()
                                : on_more ? more.size()
                                          : gaits.sequences.size();
          const std::size_t at = *gait.index - first;
          const bool next = c.action == ActionId::GaitNext;
          gait = {
              first + (next ? (at + 1) % n : (at + n - 1) % n),
              std::string("reached by ") + (next ? "gait.next" : "gait.prev") + " at line " + line};
        }
        continue;
      case ActionId::SequenceNext:
      case ActionId::SequenceBack:
      case ActionId::SequencePause:
      case ActionId::SequenceAbort:
        if (gait.index && (*gait.index < gaits.gaits.size() || *gait.index >= library)) {
          problem(step, std::string(action_info(c.action).name) + ": gait '" +
                            source_name(gaits, *gait.index, more) + "' (" + gait.how +
                            ") is not a sequence: select one first");
        }
        continue;
      case ActionId::GaitSet:
      case ActionId::GaitIncrease:
      case ActionId::GaitDecrease:
        break;
      default:
        continue;
    }
    if (!gait.index) continue;
    const std::vector<config::ParamFact>& own = params[*gait.index];
    const std::string gait_text = std::string(*gait.index < gaits.gaits.size() ? "gait '"
                                              : *gait.index >= library         ? "source '"
                                                                               : "sequence '") +
                                  source_name(gaits, *gait.index, more) + "' (" + gait.how + ")";
    const auto known = std::find_if(own.begin(), own.end(),
                                    [&](const config::ParamFact& p) { return p.path == text; });
    if (known == own.end()) {
      std::string message = gait_text + " has no parameter '" + text + "'";
      // Another gait that has it is the likelier mistake than a typo: the script forgot to
      // select it.
      std::optional<std::string> owner;
      for (std::size_t g = 0; g < params.size() && !owner; ++g) {
        for (const config::ParamFact& p : params[g]) {
          if (p.path == text) owner = source_name(gaits, g, more);
        }
      }
      if (owner) {
        message += " (gait '" + *owner + "' has it: select it first)";
      } else {
        std::vector<std::string> paths;
        for (const config::ParamFact& p : own) paths.push_back(p.path);
        message += config::suggestion(text, paths);
      }
      problem(step, std::move(message));
      continue;
    }
    // NaN fails both comparisons, so it is refused here too (the loader refuses it first).
    if (c.action == ActionId::GaitSet &&
        !(c.value >= known->range.min && c.value <= known->range.max)) {
      problem(step, "'gait.set " + text + "' value " + config::format_number(c.value) +
                        " is outside [" + config::format_number(known->range.min) + ", " +
                        config::format_number(known->range.max) + "], the range of " + gait_text);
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
