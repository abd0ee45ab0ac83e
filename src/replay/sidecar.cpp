// Reads the recording's sidecar JSON: a small strict JSON reader for the strings it holds.
#include "sidecar.hpp"

#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "snake/control/recording_metadata.hpp"

namespace snake {
namespace {

/// A JSON value: only what the sidecar needs kept (strings and objects); numbers, booleans,
/// null and arrays are checked and skipped.
struct Json {
  enum class Type { Null, String, Object, Other } type = Type::Null;
  std::string text;
  std::map<std::string, Json> members;

  const Json* get(const std::string& key) const {
    const auto it = members.find(key);
    return it == members.end() ? nullptr : &it->second;
  }
  std::string string_at(const std::string& key) const {
    const Json* j = get(key);
    return j != nullptr && j->type == Type::String ? j->text : std::string();
  }
};

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s) {}

  bool parse(Json& out, std::string& why) {
    if (!value(out, 0) || (skip(), i_ != s_.size())) {
      why = "not valid JSON near byte " + std::to_string(i_ + 1);
      return false;
    }
    return true;
  }

 private:
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t'))
      ++i_;
  }
  bool literal(std::string_view word) {
    if (s_.compare(i_, word.size(), word) != 0) return false;
    i_ += word.size();
    return true;
  }
  bool value(Json& out, int depth) {
    if (depth > 32) return false;
    skip();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '"') {
      out.type = Json::Type::String;
      return string(out.text);
    }
    if (c == '{') return object(out, depth);
    out.type = Json::Type::Other;
    if (c == '[') return array(depth);
    if (c == 't') return literal("true");
    if (c == 'f') return literal("false");
    if (c == 'n') {
      out.type = Json::Type::Null;
      return literal("null");
    }
    const std::size_t start = i_;
    while (i_ < s_.size() &&
           std::string_view("+-0123456789.eE").find(s_[i_]) != std::string_view::npos)
      ++i_;
    return i_ > start;
  }
  bool object(Json& out, int depth) {
    out.type = Json::Type::Object;
    ++i_;
    skip();
    if (i_ < s_.size() && s_[i_] == '}') return ++i_, true;
    while (true) {
      skip();
      std::string key;
      if (i_ >= s_.size() || s_[i_] != '"' || !string(key)) return false;
      skip();
      if (i_ >= s_.size() || s_[i_] != ':') return false;
      ++i_;
      Json v;
      if (!value(v, depth + 1)) return false;
      out.members[key] = std::move(v);
      skip();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == '}') return ++i_, true;
      return false;
    }
  }
  bool array(int depth) {
    ++i_;
    skip();
    if (i_ < s_.size() && s_[i_] == ']') return ++i_, true;
    while (true) {
      Json v;
      if (!value(v, depth + 1)) return false;
      skip();
      if (i_ < s_.size() && s_[i_] == ',') {
        ++i_;
        continue;
      }
      if (i_ < s_.size() && s_[i_] == ']') return ++i_, true;
      return false;
    }
  }
  bool string(std::string& out) {
    ++i_;  // the opening quote
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) return false;
      const char e = s_[i_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        case 'b':
        case 'f':
          out += ' ';
          break;
        case 'u': {
          if (i_ + 4 > s_.size()) return false;
          unsigned cp = 0;
          for (int k = 0; k < 4; ++k) {
            const char h = s_[i_++];
            cp <<= 4;
            if (h >= '0' && h <= '9')
              cp |= static_cast<unsigned>(h - '0');
            else if (h >= 'a' && h <= 'f')
              cp |= static_cast<unsigned>(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F')
              cp |= static_cast<unsigned>(h - 'A' + 10);
            else
              return false;
          }
          // UTF-8 of the code point (surrogates are not paired: shown as U+FFFD).
          if (cp >= 0xD800 && cp <= 0xDFFF) cp = 0xFFFD;
          if (cp < 0x80) {
            out += static_cast<char>(cp);
          } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          }
          break;
        }
        default:
          return false;
      }
    }
    return false;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace

bool parse_sidecar(const std::string& text, const std::string& name, Recording& recording,
                   std::string& error) {
  Json root;
  std::string why;
  if (!Parser(text).parse(root, why)) {
    error = name + ": " + why + " (the sidecar is ignored)";
    return false;
  }
  if (root.type != Json::Type::Object) {
    error = name + ": not a JSON object (the sidecar is ignored)";
    return false;
  }
  if (const Json* robot = root.get("robot"); robot != nullptr) {
    recording.robot_name = robot->string_at("name");
    recording.robot_file = robot->string_at("file");
  }
  recording.version = root.string_at("version");
  recording.started_utc = root.string_at("started_utc");
  if (const Json* flight = root.get("flight"); flight != nullptr) {
    recording.flight_reason = flight->string_at("reason");
  }
  return true;
}

bool read_sidecar(const std::string& csv_path, Recording& recording, std::string& error) {
  const std::string path = sidecar_path(csv_path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;  // none: a recording from elsewhere, or copied without it
  std::ostringstream text;
  text << in.rdbuf();
  return parse_sidecar(text.str(), path, recording, error);
}

}  // namespace snake
