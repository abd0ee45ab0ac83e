// Writes whole sequence and gait files from their specs, keeping an edited sequence's comments.
#include "snake/config/sequence_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "snake/config/gait_writer.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

/// A TOML basic string holding exactly `s`.
std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + '"';
}

std::string number(double value, std::string_view what) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + " is not a finite number");
  }
  return toml_number_text(value);
}

/// A keyframe angle: a plain number when it is one, else its expression as written.
std::string angle_text(const Expression& e) {
  if (e.is_constant()) {
    const double v = e.evaluate({});
    if (std::isfinite(v) && Expression::constant(v).text() == e.text()) {
      return toml_number_text(v, true);
    }
  }
  return toml_string(e.text());
}

const char* interpolation_name(Interpolation i) {
  return i == Interpolation::Linear ? "linear" : "smooth";
}

// ---- the comments an edited file keeps ----

bool is_comment(std::string_view line) {
  const std::size_t at = line.find_first_not_of(" \t\r");
  return at != std::string_view::npos && line[at] == '#';
}

bool is_blank(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

/// The comment blocks of an original file, taken by the writer as it meets their headers.
class Notes {
 public:
  explicit Notes(std::string_view text) {
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t nl = text.find('\n', start);
      const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
      std::string_view line = text.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      lines_.push_back(line);
      if (nl == std::string_view::npos) break;
      start = nl + 1;
    }
    while (leading_end_ < lines_.size() &&
           (is_comment(lines_[leading_end_]) || is_blank(lines_[leading_end_]))) {
      ++leading_end_;
    }
    std::size_t last = leading_end_;
    while (last > 0 && is_blank(lines_[last - 1])) --last;
    for (std::size_t i = 0; i < last; ++i) leading_.append(lines_[i]).append("\n");

    Diagnostics ignored;
    const auto doc = config::parse_toml(text, "", ignored);
    if (!doc) return;
    if (const toml::table* params = (*doc)["params"].as_table()) {
      for (const auto& [key, node] : *params) {
        headers_["[params." + std::string(key.str()) + "]"] = above(node);
      }
    }
    if (const toml::node* segments = doc->get("segments"))
      headers_["[segments]"] = above(*segments);
    const toml::array* phases = (*doc)["phase"].as_array();
    if (phases == nullptr) return;
    for (const toml::node& p : *phases) {
      const toml::table* t = p.as_table();
      if (t == nullptr) continue;
      const std::string phase = (*t)["name"].value_or(std::string());
      phases_.push_back({phase, above(p), false});
      const toml::array* keyframes = (*t)["keyframe"].as_array();
      if (keyframes == nullptr) continue;
      for (const toml::node& k : *keyframes) {
        const std::string name =
            k.as_table() ? (*k.as_table())["name"].value_or(std::string()) : std::string();
        if (!name.empty()) keyframes_.push_back({phase + '\n' + name, above(k), false});
      }
    }
  }

  const std::string& leading() const { return leading_; }

  std::string header(const std::string& header) const {
    const auto it = headers_.find(header);
    return it != headers_.end() ? it->second : std::string();
  }
  /// The comments of the first phase of this name not yet taken.
  std::string phase(const std::string& name) { return take(phases_, name); }
  std::string keyframe(const std::string& phase, const std::string& name) {
    return name.empty() ? std::string() : take(keyframes_, phase + '\n' + name);
  }

 private:
  struct Block {
    std::string key;
    std::string text;
    bool taken = false;
  };

  static std::string take(std::vector<Block>& blocks, const std::string& key) {
    for (Block& b : blocks) {
      if (b.taken || b.key != key) continue;
      b.taken = true;
      return b.text;
    }
    return {};
  }

  /// The comment lines right above the header of table `node`, after the leading block.
  std::string above(const toml::node& node) const {
    const auto line = static_cast<std::size_t>(node.source().begin.line);
    if (line < 2 || line > lines_.size()) return {};
    std::size_t first = line - 1;  // 0-based index of the header line
    while (first > leading_end_ && is_comment(lines_[first - 1])) --first;
    std::string out;
    for (std::size_t i = first; i + 1 < line; ++i) out.append(lines_[i]).append("\n");
    return out;
  }

  std::vector<std::string_view> lines_;
  std::size_t leading_end_ = 0;
  std::string leading_;
  std::map<std::string, std::string> headers_;
  std::vector<Block> phases_;
  std::vector<Block> keyframes_;
};

// ---- sequences ----

std::string base_text(const Keyframe& k, const SequenceSpec& spec) {
  const std::vector<std::size_t>& m = k.base_modules;
  for (std::size_t i = 1; i < m.size(); ++i) {
    if (m[i] != m[i - 1] + 1) {
      throw std::invalid_argument("keyframe '" + k.name +
                                  "': its base is not one run of modules first..last");
    }
  }
  if (m.back() >= spec.module_count) {
    throw std::invalid_argument("keyframe '" + k.name + "': its base has no such module");
  }
  for (const BodySegment& s : spec.segments) {
    if (s.first == m.front() && s.last == m.back()) return toml_string(s.name);
  }
  return "[" + std::to_string(m.front()) + ", " + std::to_string(m.back()) + "]";
}

std::string angles_text(const Keyframe& k, const SequenceSpec& spec) {
  if (k.angles_deg.size() != spec.module_count) {
    throw std::invalid_argument("keyframe '" + k.name + "' has " +
                                std::to_string(k.angles_deg.size()) + " angles for " +
                                std::to_string(spec.module_count) + " modules");
  }
  std::vector<std::string> items;
  std::size_t width = 0;
  for (const Expression& e : k.angles_deg) {
    items.push_back(angle_text(e));
    width += items.back().size() + 2;
  }
  if (width <= 80) {  // sixteen small numbers fit a line
    std::string out = "[";
    for (std::size_t i = 0; i < items.size(); ++i) out += (i == 0 ? "" : ", ") + items[i];
    return out + "]";
  }
  // Else lines of at most eight angles (a lone long expression gets a line of its own), so that
  // a module is found by counting.
  std::string out = "[";
  std::size_t on_line = 0;
  std::size_t line_width = 0;
  for (const std::string& item : items) {
    if (on_line == 0 || on_line == 8 || line_width + item.size() > 88) {
      out += "\n    ";
      on_line = 0;
      line_width = 4;
    } else {
      out += ' ';
    }
    out += item + ",";
    ++on_line;
    line_width += item.size() + 2;
  }
  return out + "\n  ]";
}

/// The interpolation the file states: gait phases get it (they have no setting of their own).
Interpolation file_interpolation(const SequenceSpec& spec) {
  for (const SequencePhase& p : spec.phases) {
    if (p.is_gait()) return p.interpolation;
  }
  return spec.phases.empty() ? Interpolation::Smooth : spec.phases.front().interpolation;
}

std::string sequence_text(const SequenceSpec& spec, Notes* notes) {
  std::string out;
  if (notes != nullptr && !notes->leading().empty()) out += notes->leading() + "\n";
  const Interpolation interpolation = file_interpolation(spec);
  out += "kind = \"sequence\"\n";
  out += "name = " + toml_string(spec.name) + "\n";
  out += "description = " + toml_string(spec.description) + "\n";
  out += "transition_s = " + number(spec.transition_s, "transition_s") + "\n";
  out += std::string("loop = ") + (spec.loop ? "true" : "false") + "\n";
  out += std::string("interpolation = \"") + interpolation_name(interpolation) + "\"\n";
  for (const SequenceParam& p : spec.params) {
    const std::string header = "[params." + p.name + "]";
    out += "\n" + (notes ? notes->header(header) : std::string()) + header + "\n";
    out += "value = " + number(p.value, p.name) + "\n";
    out += "min = " + number(p.range.min, p.name) + "\n";
    out += "max = " + number(p.range.max, p.name) + "\n";
    out += "step = " + number(p.range.step, p.name) + "\n";
  }
  if (!spec.segments.empty()) {
    out += "\n" + (notes ? notes->header("[segments]") : std::string()) + "[segments]\n";
    for (const BodySegment& s : spec.segments) {
      out += s.name + " = [" + std::to_string(s.first) + ", " + std::to_string(s.last) + "]\n";
    }
  }
  for (const SequencePhase& p : spec.phases) {
    out += "\n" + (notes ? notes->phase(p.name) : std::string()) + "[[phase]]\n";
    out += "name = " + toml_string(p.name) + "\n";
    if (p.is_gait()) {
      out += "gait = " + toml_string(p.gait_name) + "\n";
      switch (p.end) {
        case GaitPhaseEnd::Cycles:
          out += "cycles = " + number(p.cycles, "cycles") + "\n";
          break;
        case GaitPhaseEnd::Time:
          out += "duration_s = " + number(p.duration_s, "duration_s") + "\n";
          break;
        case GaitPhaseEnd::Operator:
          out += "until = \"operator\"\n";
          break;
      }
      if (p.wait && p.end != GaitPhaseEnd::Operator) out += "wait = true\n";
      continue;
    }
    if (p.keyframes.empty()) {
      throw std::invalid_argument("phase '" + p.name + "' has neither a gait nor keyframes");
    }
    if (p.interpolation != interpolation) {
      out += std::string("interpolation = \"") + interpolation_name(p.interpolation) + "\"\n";
    }
    if (p.wait) out += "wait = true\n";
    for (const Keyframe& k : p.keyframes) {
      out += "\n";
      if (notes != nullptr) out += notes->keyframe(p.name, k.name);
      out += "  [[phase.keyframe]]\n";
      if (!k.name.empty()) out += "  name = " + toml_string(k.name) + "\n";
      out += "  move_s = " + number(k.move_s, "move_s") + "\n";
      if (k.hold_s != 0.0) out += "  hold_s = " + number(k.hold_s, "hold_s") + "\n";
      if (!k.base_modules.empty()) out += "  base = " + base_text(k, spec) + "\n";
      out += "  angles = " + angles_text(k, spec) + "\n";
    }
  }
  return out;
}

// ---- gaits ----

void write_wave_keys(std::string& out, const AxisWave& w) {
  for (std::size_t i = 0; i < kWaveKeyCount; ++i) {
    const auto key = static_cast<WaveKey>(i);
    const double v = w.field(key);
    // The profile scales default to 1: written only when the gait has one.
    if (i >= kBaseWaveKeyCount && v == 1.0) continue;
    out += std::string(wave_key_name(key)) + " = " + number(v, wave_key_name(key)) + "\n";
  }
}

}  // namespace

std::string sequence_file_text(const SequenceSpec& spec) {
  return sequence_text(spec, nullptr);
}

std::string sequence_file_text(const SequenceSpec& spec, std::string_view original_text) {
  Notes notes(original_text);
  return sequence_text(spec, &notes);
}

std::string gait_file_text(const GaitSpec& gait) {
  std::string out = "schema = 1\n";
  out += "name = " + toml_string(gait.name) + "\n";
  out += "description = " + toml_string(gait.description) + "\n";
  out += "transition_s = " + number(gait.transition_s, "transition_s") + "\n";
  for (Axis a : {Axis::Vertical, Axis::Lateral}) {
    const AxisWave& w = gait.axis(a);
    out += std::string("\n[") + axis_name(a) + "]\n";
    write_wave_keys(out, w);
    for (const SineComponent& c : w.extra) {
      out += std::string("\n[[") + axis_name(a) + ".component]]\n";
      out += "amplitude_deg = " + number(c.amplitude_deg, "amplitude_deg") + "\n";
      out += "spatial_freq_deg = " + number(c.spatial_freq_deg, "spatial_freq_deg") + "\n";
      out += "temporal_freq_deg_s = " + number(c.temporal_freq_deg_s, "temporal_freq_deg_s") + "\n";
      out += "phase_deg = " + number(c.phase_deg, "phase_deg") + "\n";
    }
  }
  for (const Segment& s : gait.segments) {
    out += "\n[[segment]]\n";
    out += "name = " + toml_string(s.name) + "\n";
    out += "from_fraction = " + number(s.from_fraction, "from_fraction") + "\n";
    out += "to_fraction = " + number(s.to_fraction, "to_fraction") + "\n";
    for (Axis a : {Axis::Vertical, Axis::Lateral}) {
      const AxisOverride& ov = s.axes[static_cast<std::size_t>(a)];
      std::string body;
      std::string negate;
      for (std::size_t i = 0; i < kWaveKeyCount; ++i) {
        const char* key = wave_key_name(static_cast<WaveKey>(i));
        if (ov.value[i]) body += std::string(key) + " = " + number(*ov.value[i], key) + "\n";
        if (ov.negate[i]) negate += (negate.empty() ? "\"" : ", \"") + std::string(key) + "\"";
      }
      if (!negate.empty()) body += "negate = [" + negate + "]\n";
      if (!body.empty()) out += std::string("[segment.") + axis_name(a) + "]\n" + body;
    }
  }
  if (gait.corner_bend) {
    const CornerBend& b = *gait.corner_bend;
    out += "\n[corner_bend]\n";
    out += "angle_deg = " + number(b.angle_deg, "angle_deg") + "\n";
    out += "start_module = " + number(b.start_module, "start_module") + "\n";
    out += "modules_per_cycle = " + number(b.modules_per_cycle, "modules_per_cycle") + "\n";
    out += std::string("repeat = ") + (b.repeat ? "true" : "false") + "\n";
  }
  if (!gait.tuning.empty()) {
    // Dotted keys: the loader reads [tuning] by the parameter paths, at any depth.
    out += "\n[tuning]\n";
    for (const auto& [path, range] : gait.tuning) {
      out += path + " = { min = " + number(range.min, path) + ", max = " + number(range.max, path) +
             ", step = " + number(range.step, path) + " }\n";
    }
  }
  return out;
}

}  // namespace snake
