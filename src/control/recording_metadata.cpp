// The recordings' sidecar JSON: written by hand (a few strings and numbers need no library).
#include "snake/control/recording_metadata.hpp"

#include <cstdio>
#include <ctime>

namespace snake {

namespace {

/// Length of the valid UTF-8 sequence starting at s[i] (a lead byte of 0x80 or more), 0 when
/// it is not one: overlong forms, surrogates and code points past U+10FFFF are invalid too.
std::size_t utf8_sequence(std::string_view s, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = at(i);
  std::size_t length = 0;
  unsigned char second_min = 0x80;
  unsigned char second_max = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) second_min = 0xA0;
    if (lead == 0xED) second_max = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) second_min = 0x90;
    if (lead == 0xF4) second_max = 0x8F;
  } else {
    return 0;
  }
  if (i + length > s.size()) return 0;
  if (at(i + 1) < second_min || at(i + 1) > second_max) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  }
  return length;
}

void append_uint(std::string& out, std::uint64_t v) {
  out += std::to_string(v);
}

void append_string_array(std::string& out, const std::vector<std::string>& items) {
  out += '[';
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    append_json_string(out, items[i]);
  }
  out += ']';
}

/// `"key": ` on its own indented line.
void key(std::string& out, std::string_view name, int indent = 2) {
  out.append(static_cast<std::size_t>(indent), ' ');
  append_json_string(out, name);
  out += ": ";
}

}  // namespace

std::string iso8601_utc(std::chrono::system_clock::time_point t) {
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
  std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  long millis = static_cast<long>(ms % 1000);
  if (millis < 0) {
    millis += 1000;
    --seconds;
  }
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buf[40];
  const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(buf + n, sizeof buf - n, ".%03ldZ", millis);
  return buf;
}

void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_sequence(s, i);
      if (n == 0) {
        out += "\\ufffd";
        ++i;
      } else {
        out.append(s.substr(i, n));
        i += n;
      }
      continue;
    }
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
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (c < 0x20 || c == 0x7F) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
    ++i;
  }
  out += '"';
}

std::string metadata_json(const RecordingMetadata& m, std::string_view file,
                          const std::vector<std::string>& gait_names, std::size_t modules,
                          const FlightInfo* flight) {
  std::string out = "{\n";
  key(out, "schema");
  out += "1,\n";
  key(out, "kind");
  append_json_string(out, flight != nullptr ? "flight" : "recording");
  out += ",\n";
  key(out, "file");
  append_json_string(out, file);
  out += ",\n";
  key(out, "program");
  append_json_string(out, "snake-console");
  out += ",\n";
  key(out, "version");
  append_json_string(out, m.version);
  out += ",\n";
  key(out, "started_utc");
  append_json_string(out, m.started_utc);
  out += ",\n";
  key(out, "command_line");
  append_string_array(out, m.command_line);
  out += ",\n";
  key(out, "robot");
  out += "{\"name\": ";
  append_json_string(out, m.robot_name);
  out += ", \"file\": ";
  append_json_string(out, m.robot_file);
  out += "},\n";
  key(out, "modules");
  append_uint(out, modules);
  out += ",\n";
  key(out, "selected_gait");
  if (m.selected_gait.empty()) {
    out += "null";
  } else {
    append_json_string(out, m.selected_gait);
  }
  out += ",\n";
  key(out, "gaits");
  out += '[';
  for (std::size_t g = 0; g < gait_names.size(); ++g) {
    out += g > 0 ? ",\n    " : "\n    ";
    out += "{\"name\": ";
    append_json_string(out, gait_names[g]);
    out += ", \"file\": ";
    append_json_string(out, g < m.gait_files.size() ? m.gait_files[g] : std::string());
    out += '}';
  }
  out += gait_names.empty() ? "]" : "\n  ]";
  if (flight != nullptr) {
    out += ",\n";
    key(out, "flight");
    out += "{\n";
    key(out, "reason", 4);
    append_json_string(out, flight->reason);
    out += ",\n";
    key(out, "written_utc", 4);
    append_json_string(out, flight->written_utc);
    out += ",\n";
    key(out, "ticks", 4);
    append_uint(out, flight->ticks);
    out += ",\n";
    key(out, "first_tick", 4);
    append_uint(out, flight->first_tick);
    out += ",\n";
    key(out, "last_tick", 4);
    append_uint(out, flight->last_tick);
    out += "\n  }";
  }
  out += "\n}\n";
  return out;
}

std::string sidecar_path(std::string_view recording) {
  std::string path(recording);
  path += ".json";
  return path;
}

}  // namespace snake
