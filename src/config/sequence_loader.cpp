// Loads sequence files (gaits/*.toml with kind = "sequence") into SequenceSpecs, every problem
// reported at path:line:col, an expression's at its character.
#include <algorithm>
#include <string>
#include <vector>

#include "angle_reader.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/core/did_you_mean.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

using config::Position;
using config::TableReader;

// Values outside these are never meaningful; the real checks follow.
constexpr double kAnyValue = 1e6;

/// Words an expression reads as constants or functions: a parameter of that name could never be
/// used (pi) or would read like a call.
const std::vector<std::string> kReservedWords = {"pi",   "sin",  "cos",   "tan",  "asin",
                                                 "acos", "atan", "atan2", "sqrt", "abs",
                                                 "min",  "max",  "clamp"};

const std::vector<std::string> kEndKeys = {"cycles", "duration_s", "until"};

std::string quoted(std::string_view s) {
  std::string out(1, '\'');
  out.append(s).append(1, '\'');
  return out;
}

/// The module a pose key names ("m0" .. "m15", no leading zeros), if it is one.
std::optional<std::size_t> module_key(std::string_view key) {
  if (key.size() < 2 || key[0] != 'm' || (key[1] == '0' && key.size() > 2)) return std::nullopt;
  std::size_t n = 0;
  for (char c : key.substr(1)) {
    if (c < '0' || c > '9' || n > 100000) return std::nullopt;
    n = n * 10 + static_cast<std::size_t>(c - '0');
  }
  return n;
}

SourceSpot spot(Position p) {
  return {p.line, p.column};
}

Axis other(Axis a) {
  return a == Axis::Vertical ? Axis::Lateral : Axis::Vertical;
}

/// Reads one sequence file. Keeps the pose built so far, since a keyframe changes only the
/// modules it gives.
class SequenceReader {
 public:
  SequenceReader(std::string_view text, const std::string& path, std::size_t module_count,
                 Axis even_axis, Diagnostics& diags)
      : path_(path),
        modules_(module_count),
        even_axis_(even_axis),
        diags_(diags),
        angles_(text, path, diags),
        pose_(module_count) {}

  std::optional<SequenceSpec> read(const toml::table& doc) {
    SequenceSpec spec;
    spec.source_path = path_;
    spec.module_count = modules_;
    TableReader r(doc, "the top level", path_, diags_);
    if (auto kind = r.string("kind", true); !kind || *kind != "sequence") {
      if (kind) {
        r.error_at(*doc.get("kind"), "'kind' is " + quoted(*kind) +
                                         "; the only kind is 'sequence' (a gait file has no "
                                         "'kind', but [vertical] and [lateral] tables)");
      }
      return std::nullopt;  // what else the file holds depends on what it is
    }
    if (auto v = r.string("name", true)) {
      spec.name = *v;
      if (!config::is_identifier(*v)) {
        r.error_at(*doc.get("name"),
                   "'name' must be lower case letters, digits and '_', "
                   "starting with a letter (it is used by --gait)");
      }
    }
    if (auto v = r.string("description", true)) spec.description = *v;
    if (auto v = r.number("transition_s", false, 0.0, 30.0)) spec.transition_s = *v;
    if (auto v = r.boolean("loop", false)) spec.loop = *v;
    Interpolation interpolation = Interpolation::Smooth;
    if (auto v = r.choice("interpolation", false, {"smooth", "linear"})) {
      interpolation = *v == "linear" ? Interpolation::Linear : Interpolation::Smooth;
    }
    if (const toml::table* t = r.table("params", false)) read_params(*t, spec);
    if (const toml::table* t = r.table("segments", false)) read_segments(*t, spec);
    if (const toml::array* phases = r.table_array("phase", true)) {
      std::size_t i = 0;
      for (const toml::node& node : *phases) {
        read_phase(*node.as_table(), ++i, interpolation, spec);
      }
    }
    r.finish();
    if (!diags_.empty()) return std::nullopt;
    return spec;
  }

 private:
  void error_at(const toml::node& node, std::string message) {
    error_at(config::position_of(node), std::move(message));
  }
  void error_at(Position p, std::string message) {
    diags_.push_back({path_, p.line, p.column, std::move(message)});
  }

  void read_params(const toml::table& t, SequenceSpec& spec) {
    for (const config::Entry& e : config::in_file_order(t)) {
      const std::string name(e.key);
      bool ok = true;
      if (!config::is_identifier(name) ||
          std::find(kReservedWords.begin(), kReservedWords.end(), name) != kReservedWords.end()) {
        error_at(e.key_position, "parameter name " + quoted(name) +
                                     " must be lower case letters, digits and '_', starting "
                                     "with a letter, and not a word of expressions (pi, sin...)");
        ok = false;
      }
      SequenceParam param{name, 0.0, {}};
      const toml::table* pt = e.node->as_table();
      if (pt == nullptr) {
        error_at(*e.node, "[params] entries are tables such as [params." + name +
                              "] with value, min and max; " + quoted(name) + " is " +
                              config::type_name(*e.node));
        ok = false;
      } else {
        TableReader r(*pt, "[params." + name + "]", path_, diags_);
        const auto value = r.number("value", true, -kAnyValue, kAnyValue);
        const auto min = r.number("min", true, -kAnyValue, kAnyValue);
        const auto max = r.number("max", true, -kAnyValue, kAnyValue);
        const auto step = r.number("step", false, -kAnyValue, kAnyValue);
        r.finish();
        ok = ok && value && min && max && (step || !pt->contains("step"));
        if (min && max && !(*min < *max)) {
          r.error_at(*pt->get("min"), "'min' in [params." + name + "] must be below 'max'");
          ok = false;
        } else if (value && min && max && (*value < *min || *value > *max)) {
          r.error_at(*pt->get("value"), "'value' in [params." + name + "] is " +
                                            config::format_number(*value) +
                                            ", outside its range [" + config::format_number(*min) +
                                            ", " + config::format_number(*max) + "]");
          ok = false;
        } else if (step && min && max && !(*step > 0.0 && *step <= *max - *min)) {
          r.error_at(*pt->get("step"),
                     "'step' in [params." + name + "] must be above 0 and at most max - min");
          ok = false;
        }
        param.value = value.value_or(0.0);
        param.range = {min.value_or(0.0), max.value_or(0.0), 0.0};
        if (min && max) param.range.step = step.value_or((*max - *min) / 20.0);
      }
      angles_.add_param(name, param.value, ok);
      spec.params.push_back(std::move(param));
    }
  }

  void read_segments(const toml::table& t, SequenceSpec& spec) {
    for (const config::Entry& e : config::in_file_order(t)) {
      const std::string name(e.key);
      if (!config::is_identifier(name) || name == "vertical" || name == "lateral" ||
          module_key(name)) {
        error_at(e.key_position, "segment name " + quoted(name) +
                                     " must be lower case letters, digits and '_', starting "
                                     "with a letter, and not 'vertical', 'lateral' or a module "
                                     "(m0, m1...)");
        bad_segments_.push_back(name);
        continue;
      }
      const auto range = module_range(*e.node, "segment " + quoted(name) + " in [segments]");
      if (!range) {
        bad_segments_.push_back(name);
        continue;
      }
      const auto overlap = std::find_if(
          spec.segments.begin(), spec.segments.end(),
          [&](const BodySegment& s) { return range->first <= s.last && s.first <= range->second; });
      if (overlap != spec.segments.end()) {
        error_at(*e.node, "segment " + quoted(name) + " [" + std::to_string(range->first) + ", " +
                              std::to_string(range->second) + "] overlaps segment " +
                              quoted(overlap->name) + " [" + std::to_string(overlap->first) + ", " +
                              std::to_string(overlap->last) + "]");
        bad_segments_.push_back(name);
        continue;
      }
      spec.segments.push_back({name, range->first, range->second});
    }
  }

  /// `[first, last]`: two module indices of the robot, first <= last.
  std::optional<std::pair<std::size_t, std::size_t>> module_range(const toml::node& node,
                                                                  const std::string& what) {
    const toml::array* a = node.as_array();
    std::optional<std::int64_t> first, last;
    if (a != nullptr && a->size() == 2) {
      first = (*a)[0].value_exact<std::int64_t>();
      last = (*a)[1].value_exact<std::int64_t>();
    }
    if (!first || !last) {
      error_at(node, what + " must be [first, last], two module indices (0 = head)");
      return std::nullopt;
    }
    const auto n = static_cast<std::int64_t>(modules_);
    if (*first < 0 || *last >= n || *first > *last) {
      error_at(node, what + " is [" + std::to_string(*first) + ", " + std::to_string(*last) +
                         "]; it must have first <= last within the robot's modules 0 to " +
                         std::to_string(n - 1));
      return std::nullopt;
    }
    return std::pair{static_cast<std::size_t>(*first), static_cast<std::size_t>(*last)};
  }

  void read_phase(const toml::table& t, std::size_t index, Interpolation interpolation,
                  SequenceSpec& spec) {
    const std::string context = "[[phase]] #" + std::to_string(index);
    TableReader r(t, context, path_, diags_);
    SequencePhase phase;
    phase.where = spot(config::position_of(t));
    phase.interpolation = interpolation;
    if (auto v = r.string("name", true)) {
      phase.name = *v;
      if (v->empty()) r.error_at(*t.get("name"), "'name' in " + context + " must not be empty");
    }
    const auto wait = r.boolean("wait", false);
    phase.wait = wait.value_or(false);
    if (t.contains("gait")) {
      read_gait_phase(r, t, phase, wait);
    } else {
      read_keyframe_phase(r, t, phase, context, spec);
    }
    r.finish();
    spec.phases.push_back(std::move(phase));
  }

  void read_gait_phase(TableReader& r, const toml::table& t, SequencePhase& phase,
                       std::optional<bool> wait) {
    const std::string what = "gait phase " + quoted(phase.name);
    if (auto g = r.string("gait", true)) {
      phase.gait_name = *g;
      // The gait's name is what resolving it reports on (resolve_sequence_gaits).
      phase.where = spot(config::position_of(*t.get("gait")));
      if (g->empty()) r.error_at(*t.get("gait"), "'gait' in " + what + " must name a gait");
    }
    std::vector<config::Entry> ends;
    for (const config::Entry& e : config::in_file_order(t)) {
      if (std::find(kEndKeys.begin(), kEndKeys.end(), e.key) != kEndKeys.end()) ends.push_back(e);
    }
    if (auto v = r.number("cycles", false, -kAnyValue, kAnyValue)) {
      phase.end = GaitPhaseEnd::Cycles;
      phase.cycles = *v;
      if (!(*v > 0.0)) r.error_at(*t.get("cycles"), "'cycles' in " + what + " must be above 0");
    }
    if (auto v = r.number("duration_s", false, -kAnyValue, kAnyValue)) {
      phase.end = GaitPhaseEnd::Time;
      phase.duration_s = *v;
      if (!(*v > 0.0)) {
        r.error_at(*t.get("duration_s"), "'duration_s' in " + what + " must be above 0");
      }
    }
    if (r.choice("until", false, {"operator"})) phase.end = GaitPhaseEnd::Operator;
    if (ends.empty()) {
      r.error(what +
              " must say when it ends: give 'cycles', 'duration_s' or 'until = " + "\"operator\"'");
    } else if (ends.size() > 1) {
      error_at(ends[1].key_position, what + " gives both " + quoted(ends[0].key) + " and " +
                                         quoted(ends[1].key) +
                                         "; give exactly one of 'cycles', 'duration_s' and "
                                         "'until'");
    }
    if (phase.end == GaitPhaseEnd::Operator && ends.size() == 1) {
      if (wait && !*wait) {
        r.error_at(*t.get("wait"), what +
                                       " ends when the operator says so, so it always waits: "
                                       "'wait = false' cannot hold");
      }
      phase.wait = true;
    }
    if (const toml::node* k = t.get("keyframe")) {
      r.allow("keyframe");
      r.error_at(*k, what + " also has keyframes; a phase either runs a gait or moves through " +
                         "keyframes");
    }
  }

  void read_keyframe_phase(TableReader& r, const toml::table& t, SequencePhase& phase,
                           const std::string& context, const SequenceSpec& spec) {
    if (auto v = r.choice("interpolation", false, {"smooth", "linear"})) {
      phase.interpolation = *v == "linear" ? Interpolation::Linear : Interpolation::Smooth;
    }
    for (const std::string& key : kEndKeys) {
      if (const toml::node* n = t.get(key)) {
        r.allow(key);
        r.error_at(*n, quoted(key) + " in " + context + " is for a gait phase, and phase " +
                           quoted(phase.name) + " names no 'gait'");
      }
    }
    r.allow("keyframe");
    const toml::node* node = t.get("keyframe");
    if (node == nullptr) {
      r.error("phase " + quoted(phase.name) +
              " has no keyframe: give one or more [[phase.keyframe]] tables, or 'gait' for a gait "
              "phase");
      return;
    }
    if (!node->is_array_of_tables() || node->as_array()->empty()) {
      r.error_at(*node, "'keyframe' in " + context + " must be [[phase.keyframe]] tables, not " +
                            config::type_name(*node));
      return;
    }
    std::size_t i = 0;
    for (const toml::node& k : *node->as_array()) {
      phase.keyframes.push_back(read_keyframe(
          *k.as_table(), "[[phase.keyframe]] #" + std::to_string(++i) + " of " + context, spec));
    }
  }

  Keyframe read_keyframe(const toml::table& t, const std::string& context,
                         const SequenceSpec& spec) {
    TableReader r(t, context, path_, diags_);
    Keyframe k;
    k.where = spot(config::position_of(t));
    if (auto v = r.string("name", false)) k.name = *v;
    if (auto v = r.number("move_s", true, -kAnyValue, kAnyValue)) {
      k.move_s = *v;
      if (!(*v > 0.0)) {
        r.error_at(*t.get("move_s"),
                   "'move_s' in " + context + " must be above 0 (seconds from the pose before)");
      }
    }
    if (auto v = r.number("hold_s", false, 0.0, kAnyValue)) k.hold_s = *v;
    r.allow("base");
    if (const toml::node* base = t.get("base")) read_base(*base, spec, k);
    if (const toml::array* angles = r.array("angles", false)) {
      if (angles->size() != modules_) {
        r.error_at(*angles, "'angles' in " + context + " has " + std::to_string(angles->size()) +
                                " angles; the robot has " + std::to_string(modules_) +
                                " modules (one angle each, head first)");
      } else {
        for (std::size_t m = 0; m < modules_; ++m) {
          if (auto e = angles_.read((*angles)[m], "angle " + std::to_string(m) + " of 'angles'")) {
            pose_[m] = *e;
          }
        }
      }
    }
    if (const toml::table* pose = r.table("pose", false)) read_pose(*pose, spec);
    r.finish();
    k.angles_deg = pose_;
    return k;
  }

  void read_base(const toml::node& node, const SequenceSpec& spec, Keyframe& k) {
    if (auto name = node.value_exact<std::string>()) {
      const auto seg = std::find_if(spec.segments.begin(), spec.segments.end(),
                                    [&](const BodySegment& s) { return s.name == *name; });
      if (seg != spec.segments.end()) {
        for (std::size_t m = seg->first; m <= seg->last; ++m) k.base_modules.push_back(m);
      } else if (!is_bad_segment(*name)) {
        std::string message = "'base' names no segment: " + quoted(*name);
        if (auto s = did_you_mean(*name, segment_names(spec)))
          message += " (did you mean '" + *s + "'?)";
        error_at(node, message);
      }
      return;
    }
    if (!node.is_array()) {
      error_at(node, std::string("'base' must be a segment name or [first, last], not ") +
                         config::type_name(node));
      return;
    }
    if (auto range = module_range(node, "'base'")) {
      for (std::size_t m = range->first; m <= range->second; ++m) k.base_modules.push_back(m);
    }
  }

  /// Applies [phase.keyframe.pose] in file order on the pose so far.
  void read_pose(const toml::table& pose, const SequenceSpec& spec) {
    for (const config::Entry& e : config::in_file_order(pose)) {
      const std::string key(e.key);
      const auto seg = std::find_if(spec.segments.begin(), spec.segments.end(),
                                    [&](const BodySegment& s) { return s.name == key; });
      if (seg != spec.segments.end()) {
        if (const toml::table* roles = e.node->as_table()) {
          read_roles(*roles, *seg);
        } else if (auto x = angles_.read(*e.node, quoted(key) + " in the pose")) {
          for (std::size_t m = seg->first; m <= seg->last; ++m) pose_[m] = *x;
        }
        continue;
      }
      if (auto m = module_key(key); m && *m < modules_) {
        if (auto x = angles_.read(*e.node, quoted(key) + " in the pose")) pose_[*m] = *x;
        continue;
      }
      if (is_bad_segment(key)) continue;  // reported where the segment is
      std::vector<std::string> candidates = segment_names(spec);
      for (std::size_t m = 0; m < modules_; ++m) {
        // Appended, not "m" + ...: that trips a false -Wrestrict in g++ 12 (PR 105329).
        candidates.push_back(std::string(1, 'm').append(std::to_string(m)));
      }
      std::string message = "unknown segment or module " + quoted(key) +
                            " in the pose (the robot's modules are m0 to m" +
                            std::to_string(modules_ - 1) + ")";
      if (auto s = did_you_mean(key, candidates)) message += " (did you mean '" + *s + "'?)";
      error_at(e.key_position, message);
    }
  }

  /// `segment = { vertical = ..., lateral = ... }`: the segment's modules of each role.
  void read_roles(const toml::table& roles, const BodySegment& seg) {
    TableReader r(roles, quoted(seg.name) + " in the pose", path_, diags_);
    for (Axis a : {Axis::Vertical, Axis::Lateral}) {
      r.allow(axis_name(a));
      const toml::node* n = roles.get(axis_name(a));
      if (n == nullptr) continue;
      auto x = angles_.read(*n, quoted(axis_name(a)) + " of " + quoted(seg.name));
      if (!x) continue;
      bool any = false;
      for (std::size_t m = seg.first; m <= seg.last; ++m) {
        if ((m % 2 == 0 ? even_axis_ : other(even_axis_)) != a) continue;
        pose_[m] = *x;
        any = true;
      }
      if (!any) {
        r.error_at(*n, "segment " + quoted(seg.name) + " has no " + axis_name(a) + " module");
      }
    }
    if (roles.empty()) r.error("give 'vertical', 'lateral' or both for " + quoted(seg.name));
    r.finish();
  }

  bool is_bad_segment(const std::string& name) const {
    return std::find(bad_segments_.begin(), bad_segments_.end(), name) != bad_segments_.end();
  }

  static std::vector<std::string> segment_names(const SequenceSpec& spec) {
    std::vector<std::string> out;
    for (const BodySegment& s : spec.segments) out.push_back(s.name);
    return out;
  }

  const std::string& path_;
  std::size_t modules_;
  Axis even_axis_;
  Diagnostics& diags_;
  config::AngleReader angles_;  ///< knows the parameters, as expressions see them
  std::vector<std::string> bad_segments_;
  std::vector<Expression> pose_;  ///< the pose so far: the file's first keyframe starts at zeros
};

}  // namespace

Loaded<SequenceSpec> load_sequence_text(std::string_view text, const std::string& path,
                                        std::size_t module_count, Axis even_module_axis) {
  Loaded<SequenceSpec> out;
  auto doc = config::parse_toml(text, path, out.diagnostics);
  if (!doc) return out;
  if (module_count == 0) {
    out.diagnostics.push_back({path, 0, 0, "a sequence is loaded for a robot with modules"});
    return out;
  }
  SequenceReader reader(text, path, module_count, even_module_axis, out.diagnostics);
  out.value = reader.read(*doc);
  config::sort_by_position(out.diagnostics);
  return out;
}

Loaded<SequenceSpec> load_sequence_file(const std::string& path, std::size_t module_count,
                                        Axis even_module_axis) {
  Loaded<SequenceSpec> out;
  auto text = config::read_text_file(path, out.diagnostics);
  if (!text) return out;
  return load_sequence_text(*text, path, module_count, even_module_axis);
}

}  // namespace snake
