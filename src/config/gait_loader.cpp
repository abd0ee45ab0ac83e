// Loads gaits/*.toml: gait files into GaitSpecs, a folder into a library of gaits and sequences,
// every problem reported at path:line:col.
#include "snake/config/gait_loader.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "snake/core/did_you_mean.hpp"
#include "snake/gait/gait_params.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

using config::Position;
using config::TableReader;

// Values outside these are never meaningful; each parameter's declared range is checked later.
constexpr double kAnyValue = 1e6;

constexpr std::array<Axis, 2> kAxes = {Axis::Vertical, Axis::Lateral};

using config::is_identifier;

/// Loads one gait file; remembers where each parameter was written so that range errors point
/// at the value.
class GaitReader {
 public:
  GaitReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  std::optional<GaitSpec> read(const toml::table& doc) {
    GaitSpec gait;
    gait.source_path = path_;
    TableReader r(doc, "the top level", path_, diags_);
    r.integer("schema", true, 1, 1);
    if (auto v = r.string("name", true)) {
      gait.name = *v;
      if (!is_identifier(*v)) {
        r.error_at(*doc.get("name"),
                   "'name' must be lower case letters, digits and '_', "
                   "starting with a letter (it is used by --gait)");
      }
    }
    if (auto v = r.string("description", true)) gait.description = *v;
    if (auto v = r.number("transition_s", false, 0.0, 30.0)) gait.transition_s = *v;
    for (Axis a : kAxes) {
      if (const toml::table* t = r.table(axis_name(a), true)) read_axis(*t, a, gait.axis(a));
    }
    if (const toml::array* segs = r.table_array("segment", false)) read_segments(*segs, gait, r);
    if (const toml::table* t = r.table("corner_bend", false)) read_corner(*t, gait);
    const toml::table* tuning = r.table("tuning", false);
    r.finish();
    if (!diags_.empty()) return std::nullopt;

    if (tuning != nullptr) read_tuning(*tuning, "", gait);
    check_ranges(gait);
    if (!diags_.empty()) return std::nullopt;
    return gait;
  }

 private:
  void remember(const std::string& param, const TableReader& r, std::string_view key) {
    positions_[param] = r.position(key);
  }

  void read_axis(const toml::table& t, Axis a, AxisWave& wave) {
    const std::string name = axis_name(a);
    TableReader r(t, "[" + name + "]", path_, diags_);
    for (std::size_t k = 0; k < kWaveKeyCount; ++k) {
      const auto key = static_cast<WaveKey>(k);
      const bool required = k < kBaseWaveKeyCount;
      if (auto v = r.number(wave_key_name(key), required, -kAnyValue, kAnyValue)) {
        wave.field(key) = *v;
        remember(name + "." + wave_key_name(key), r, wave_key_name(key));
      }
    }
    if (const toml::array* comps = r.table_array("component", false)) {
      std::size_t i = 0;
      for (const toml::node& node : *comps) {
        const std::string label = name + ".component" + std::to_string(++i);
        TableReader c(*node.as_table(), "[[" + name + ".component]] #" + std::to_string(i), path_,
                      diags_);
        SineComponent comp;
        const std::pair<const char*, double*> keys[] = {
            {"amplitude_deg", &comp.amplitude_deg},
            {"spatial_freq_deg", &comp.spatial_freq_deg},
            {"temporal_freq_deg_s", &comp.temporal_freq_deg_s},
            {"phase_deg", &comp.phase_deg}};
        for (const auto& [key, field] : keys) {
          if (auto v = c.number(key, true, -kAnyValue, kAnyValue)) {
            *field = *v;
            remember(label + "." + key, c, key);
          }
        }
        c.finish();
        wave.extra.push_back(comp);
      }
    }
    r.finish();
  }

  void read_segments(const toml::array& segs, GaitSpec& gait, TableReader& root) {
    if (segs.size() > kMaxSegments) {
      root.error_at(segs, "at most " + std::to_string(kMaxSegments) + " segments");
    }
    std::size_t i = 0;
    for (const toml::node& node : segs) {
      const toml::table& t = *node.as_table();
      TableReader r(t, "[[segment]] #" + std::to_string(++i), path_, diags_);
      Segment seg;
      if (auto v = r.string("name", true)) {
        seg.name = *v;
        const bool reserved = *v == "vertical" || *v == "lateral" || *v == "corner_bend";
        const bool taken = std::any_of(gait.segments.begin(), gait.segments.end(),
                                       [&](const Segment& s) { return s.name == *v; });
        if (!is_identifier(*v) || reserved || taken) {
          r.error_at(*t.get("name"), "segment name '" + *v +
                                         "' must be a new identifier, not "
                                         "'vertical', 'lateral' or 'corner_bend'");
        }
      }
      const auto from = r.number("from_fraction", true, 0.0, 1.0);
      const auto to = r.number("to_fraction", true, 0.0, 1.0);
      if (from && to && !(*from < *to)) {
        r.error_at(*t.get("from_fraction"), "'from_fraction' must be below 'to_fraction'");
      }
      seg.from_fraction = from.value_or(0.0);
      seg.to_fraction = to.value_or(1.0);
      for (Axis a : kAxes) {
        const toml::table* at = r.table(axis_name(a), false);
        if (at != nullptr) read_override(*at, seg, a);
      }
      r.finish();
      gait.segments.push_back(std::move(seg));
    }
  }

  void read_override(const toml::table& t, Segment& seg, Axis a) {
    AxisOverride& ov = seg.axes[static_cast<std::size_t>(a)];
    const std::string label = seg.name + "." + axis_name(a);
    TableReader r(t, "[segment." + std::string(axis_name(a)) + "] of '" + seg.name + "'", path_,
                  diags_);
    for (std::size_t k = 0; k < kWaveKeyCount; ++k) {
      const char* key = wave_key_name(static_cast<WaveKey>(k));
      if (auto v = r.number(key, false, -kAnyValue, kAnyValue)) {
        ov.value[k] = *v;
        remember(label + "." + key, r, key);
      }
    }
    if (const toml::array* negate = r.array("negate", false)) {
      for (const toml::node& n : *negate) {
        auto name = n.value_exact<std::string>();
        auto key = name ? wave_key_from_name(*name) : std::nullopt;
        if (!key) {
          r.error_at(n, "'negate' in " + r.context() + " lists wave keys such as 'phase_deg'" +
                            (name ? ", not '" + *name + "'" : std::string()));
          continue;
        }
        ov.negate[static_cast<std::size_t>(*key)] = true;
      }
    }
    r.finish();
  }

  void read_corner(const toml::table& t, GaitSpec& gait) {
    TableReader r(t, "[corner_bend]", path_, diags_);
    CornerBend bend;
    const std::pair<const char*, double*> keys[] = {{"angle_deg", &bend.angle_deg},
                                                    {"start_module", &bend.start_module},
                                                    {"modules_per_cycle", &bend.modules_per_cycle}};
    for (const auto& [key, field] : keys) {
      if (auto v = r.number(key, true, -kAnyValue, kAnyValue)) {
        *field = *v;
        remember(std::string("corner_bend.") + key, r, key);
      }
    }
    bend.repeat = r.boolean("repeat", false).value_or(false);
    r.finish();
    gait.corner_bend = bend;
  }

  /// [tuning] mirrors the parameter paths: [tuning.lateral] amplitude_deg = {min, max, step}.
  void read_tuning(const toml::table& t, const std::string& prefix, GaitSpec& gait) {
    for (const auto& [key, node] : t) {
      const std::string path =
          prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
      const toml::table* sub = node.as_table();
      if (sub == nullptr) {
        error_at(node, "[tuning] entries are tables such as { min = 0, max = 60, step = 1 }; '" +
                           path + "' is not");
        continue;
      }
      if (!sub->contains("min") && !sub->contains("max") && !sub->contains("step")) {
        read_tuning(*sub, path, gait);
        continue;
      }
      if (!find_gait_param(gait, path)) {
        std::vector<std::string> names;
        for (const ParamRef& p : gait_params(gait)) names.push_back(p.path);
        std::string message =
            "[tuning] names '" + path + "', which is not a parameter of this gait";
        if (auto s = did_you_mean(path, names)) message += " (did you mean '" + *s + "'?)";
        error_at(node, message);
        continue;
      }
      TableReader r(*sub, "[tuning] '" + path + "'", path_, diags_);
      const auto min = r.number("min", true, -kAnyValue, kAnyValue);
      const auto max = r.number("max", true, -kAnyValue, kAnyValue);
      const auto step = r.number("step", true, 1e-9, kAnyValue);
      r.finish();
      if (!min || !max || !step) continue;
      if (!(*min < *max)) {
        error_at(node, "[tuning] '" + path + "': min must be below max");
        continue;
      }
      if (*step > *max - *min) {
        error_at(node, "[tuning] '" + path + "': step is larger than the range");
        continue;
      }
      gait.tuning.emplace_back(path, ParamRange{*min, *max, *step});
    }
  }

  void check_ranges(GaitSpec& gait) {
    for (const ParamRef& p : gait_params(gait)) {
      if (*p.value >= p.range.min && *p.value <= p.range.max) continue;
      const auto it = positions_.find(p.path);
      const Position pos = it != positions_.end() ? it->second : Position{};
      // A value left at its default (a profile scale) cannot be out of range, so pos is known.
      diags_.push_back({path_, pos.line, pos.column,
                        "'" + p.path + "' is " + config::format_number(*p.value) +
                            ", outside its range [" + config::format_number(p.range.min) + ", " +
                            config::format_number(p.range.max) + "]"});
    }
  }

  void error_at(const toml::node& node, std::string message) {
    const Position p = config::position_of(node);
    diags_.push_back({path_, p.line, p.column, std::move(message)});
  }

  const std::string& path_;
  Diagnostics& diags_;
  std::map<std::string, Position> positions_;
};

}  // namespace

Loaded<GaitSpec> load_gait_text(std::string_view text, const std::string& path) {
  return config::load_text_with<GaitSpec, GaitReader>(text, path);
}

Loaded<GaitSpec> load_gait_file(const std::string& path) {
  return config::load_file_with<GaitSpec>(path, load_gait_text);
}

const GaitSpec* GaitLibrary::find(std::string_view name) const {
  for (const GaitSpec& g : gaits) {
    if (g.name == name) return &g;
  }
  return nullptr;
}

const SequenceSpec* GaitLibrary::find_sequence(std::string_view name) const {
  for (const SequenceSpec& s : sequences) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::vector<std::string> GaitLibrary::names() const {
  std::vector<std::string> out;
  for (const GaitSpec& g : gaits) out.push_back(g.name);
  for (const SequenceSpec& s : sequences) out.push_back(s.name);
  return out;
}

Diagnostics resolve_sequence_gaits(SequenceSpec& spec, const std::vector<GaitSpec>& gaits) {
  Diagnostics out;
  std::vector<std::string> names;
  for (const GaitSpec& g : gaits) names.push_back(g.name);
  for (SequencePhase& phase : spec.phases) {
    if (!phase.is_gait()) continue;
    const auto it = std::find_if(gaits.begin(), gaits.end(),
                                 [&](const GaitSpec& g) { return g.name == phase.gait_name; });
    if (it != gaits.end()) {
      phase.gait = *it;
      continue;
    }
    phase.gait.reset();
    std::string message = "gait phase '" + phase.name + "' runs gait '" + phase.gait_name +
                          "', which is not a gait of the folder";
    if (auto s = did_you_mean(phase.gait_name, names)) message += " (did you mean '" + *s + "'?)";
    out.push_back({spec.source_path, phase.where.line, phase.where.column, std::move(message)});
  }
  return out;
}

namespace {

/// The one length of every keyframe's `angles` in a sequence document, when they agree.
std::optional<std::size_t> keyframe_modules(const toml::table& doc) {
  std::optional<std::size_t> modules;
  const toml::array* phases = doc["phase"].as_array();
  if (phases == nullptr) return std::nullopt;
  for (const toml::node& phase : *phases) {
    const toml::table* p = phase.as_table();
    const toml::array* keyframes = p != nullptr ? (*p)["keyframe"].as_array() : nullptr;
    if (keyframes == nullptr) continue;
    for (const toml::node& keyframe : *keyframes) {
      const toml::table* k = keyframe.as_table();
      const toml::array* angles = k != nullptr ? (*k)["angles"].as_array() : nullptr;
      if (angles == nullptr) continue;
      if (modules && *modules != angles->size()) return std::nullopt;
      modules = angles->size();
    }
  }
  return modules;
}

}  // namespace

namespace {

/// The gaits and sequences of one folder, unresolved, with the folder's own problems: a bad
/// file, two files of one name.
struct FolderFiles {
  std::vector<GaitSpec> gaits;
  std::vector<SequenceSpec> sequences;
  std::vector<std::string> skipped;
  bool has_files = false;
};

FolderFiles read_gait_folder(const std::string& dir, const std::string& origin,
                             std::size_t module_count, Axis even_module_axis,
                             Diagnostics& diagnostics) {
  namespace fs = std::filesystem;
  FolderFiles out;
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  out.has_files = !files.empty();
  std::map<std::string, std::string> taken;  // name -> the file that has it
  auto claim = [&](const std::string& name, const char* what, const std::string& file) {
    const auto [it, fresh] = taken.emplace(name, file);
    if (!fresh) {
      diagnostics.push_back(
          {file, 0, 0,
           std::string(what) + " name '" + name + "' is already used by " + it->second});
    }
    return fresh;
  };
  for (const fs::path& file : files) {
    const std::string path = file.string();
    auto text = config::read_text_file(path, diagnostics);
    if (!text) continue;
    auto doc = config::parse_toml(*text, path, diagnostics);
    if (!doc) continue;
    // A sequence says so; a gait is told by its [vertical]/[lateral] tables, and has no kind.
    if (doc->contains("kind")) {
      // Keyframes for another robot are not an error of the file: it is not this robot's.
      if (const auto modules = keyframe_modules(*doc); modules && *modules != module_count) {
        out.skipped.push_back(path + ": keyframes for " + std::to_string(*modules) +
                              " modules, the robot has " + std::to_string(module_count) +
                              ": not loaded");
        continue;
      }
      Loaded<SequenceSpec> s = load_sequence_text(*text, path, module_count, even_module_axis);
      diagnostics.insert(diagnostics.end(), s.diagnostics.begin(), s.diagnostics.end());
      if (s.value && claim(s.value->name, "sequence", path)) {
        s.value->origin = origin;
        out.sequences.push_back(std::move(*s.value));
      }
      continue;
    }
    Loaded<GaitSpec> g = load_gait_text(*text, path);
    diagnostics.insert(diagnostics.end(), g.diagnostics.begin(), g.diagnostics.end());
    if (g.value && claim(g.value->name, "gait", path)) {
      g.value->origin = origin;
      out.gaits.push_back(std::move(*g.value));
    }
  }
  return out;
}

/// Puts `spec` in `list` in place of one of the same name (a gait and a sequence share names,
/// so `other` loses it too); says what it hid.
template <class Spec, class Other>
void overlay(std::vector<Spec>& list, std::vector<Other>& other, Spec spec,
             std::vector<std::string>& overridden) {
  const auto same = [&](const auto& s) { return s.name == spec.name; };
  auto hide = [&](auto& from) {
    const auto it = std::find_if(from.begin(), from.end(), same);
    if (it == from.end()) return;
    overridden.push_back(spec.origin + " " + spec.name + " (" + spec.source_path + ") hides " +
                         it->origin + " " + it->source_path);
    from.erase(it);
  };
  hide(list);
  hide(other);
  list.push_back(std::move(spec));
}

}  // namespace

Loaded<GaitLibrary> load_gait_folders(const std::vector<GaitFolder>& folders,
                                      std::size_t module_count, Axis even_module_axis) {
  namespace fs = std::filesystem;
  Loaded<GaitLibrary> out;
  GaitLibrary library;
  bool any_files = false;
  for (const GaitFolder& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder.path, ec)) {
      if (folder.required)
        out.diagnostics.push_back({folder.path, 0, 0, "not a directory of gait files"});
      continue;
    }
    FolderFiles files = read_gait_folder(folder.path, folder.origin, module_count, even_module_axis,
                                         out.diagnostics);
    if (!files.has_files && folder.required) {
      out.diagnostics.push_back({folder.path, 0, 0, "no gait files (*.toml) here"});
    }
    any_files = any_files || files.has_files;
    library.folders.push_back(folder);
    for (GaitSpec& g : files.gaits)
      overlay(library.gaits, library.sequences, std::move(g), library.overridden);
    for (SequenceSpec& q : files.sequences)
      overlay(library.sequences, library.gaits, std::move(q), library.overridden);
    library.skipped.insert(library.skipped.end(), files.skipped.begin(), files.skipped.end());
  }
  if (!any_files && out.diagnostics.empty()) {
    std::string where;
    for (const GaitFolder& f : folders) where += (where.empty() ? "" : ", ") + f.path;
    out.diagnostics.push_back({folders.empty() ? std::string("gaits") : folders.front().path, 0, 0,
                               "no gait files (*.toml) in any of: " + where});
  }
  std::sort(library.gaits.begin(), library.gaits.end(),
            [](const GaitSpec& a, const GaitSpec& b) { return a.name < b.name; });
  std::sort(library.sequences.begin(), library.sequences.end(),
            [](const SequenceSpec& a, const SequenceSpec& b) { return a.name < b.name; });
  // Sequences run the merged library's gaits: a user's tuned gait is the one a stair climb uses.
  for (SequenceSpec& s : library.sequences) {
    const Diagnostics d = resolve_sequence_gaits(s, library.gaits);
    out.diagnostics.insert(out.diagnostics.end(), d.begin(), d.end());
  }
  if (out.diagnostics.empty()) out.value = std::move(library);
  return out;
}

Loaded<GaitLibrary> load_gait_dir(const std::string& dir, std::size_t module_count,
                                  Axis even_module_axis) {
  return load_gait_folders({{dir, "given", true}}, module_count, even_module_axis);
}

}  // namespace snake
