// Loads an SDL game-controller database file line by line and reports each bad line.
#include "controller_db.hpp"

#include <SDL.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace snake::gamepad_detail {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  return true;
}

bool all_hex(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (std::isxdigit(static_cast<unsigned char>(c)) == 0) return false;
  }
  return true;
}

bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::vector<std::string_view> split_commas(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// The joystick side of an element, as SDL's parser reads it: [+-]bN, [+-]aN[~], hN.M.
bool valid_input(std::string_view v) {
  if (!v.empty() && (v.front() == '+' || v.front() == '-')) v.remove_prefix(1);
  if (v.size() < 2) return false;
  const char kind = v.front();
  v.remove_prefix(1);
  if (kind == 'b') return all_digits(v);
  if (kind == 'a') {
    if (v.back() == '~') v.remove_suffix(1);
    return all_digits(v);
  }
  if (kind == 'h') {
    const std::size_t dot = v.find('.');
    if (dot == std::string_view::npos) return false;
    const std::string_view mask = v.substr(dot + 1);
    return all_digits(v.substr(0, dot)) &&
           (mask == "0" || mask == "1" || mask == "2" || mask == "4" || mask == "8");
  }
  return false;
}

// The controller side: SDL's own names (its tables, so they never drift from the library).
bool known_element(std::string_view key) {
  if (!key.empty() && (key.front() == '+' || key.front() == '-')) key.remove_prefix(1);
  const std::string name(key);
  return SDL_GameControllerGetAxisFromString(name.c_str()) != SDL_CONTROLLER_AXIS_INVALID ||
         SDL_GameControllerGetButtonFromString(name.c_str()) != SDL_CONTROLLER_BUTTON_INVALID;
}

MappingLine error(std::string message) {
  return {MappingLine::Kind::Error, std::move(message)};
}

}  // namespace

MappingLine check_mapping_line(std::string_view line, std::string_view platform) {
  line = trim(line);
  if (line.empty() || line.front() == '#') return {};
  const std::vector<std::string_view> fields = split_commas(line);
  if (fields.size() < 3) return error("expected GUID,name,mappings (SDL's game-controller format)");
  const std::string_view guid = trim(fields[0]);
  if (!(guid.size() == 32 && all_hex(guid)) && !iequal(guid, "default") &&
      !iequal(guid, "xinput")) {
    return error("GUID '" + std::string(guid) + "' is not 32 hexadecimal digits");
  }
  if (trim(fields[1]).empty()) return error("the controller has no name");
  std::string_view line_platform;
  for (std::size_t i = 2; i < fields.size(); ++i) {
    const std::string_view f = trim(fields[i]);
    if (f.empty()) continue;  // a trailing comma, as SDL's database writes every line
    if (f.rfind("platform:", 0) == 0) line_platform = f.substr(9);
  }
  // Another platform's line is none of our business, as for SDL's own loader: SDL 2.26 might not
  // know its element names either.
  if (!line_platform.empty() && !iequal(line_platform, platform)) return {};
  int elements = 0;
  for (std::size_t i = 2; i < fields.size(); ++i) {
    const std::string_view f = trim(fields[i]);
    if (f.empty()) continue;
    const std::size_t colon = f.find(':');
    if (colon == std::string_view::npos || colon == 0) {
      return error("element '" + std::string(f) + "' is not name:input");
    }
    const std::string_view key = f.substr(0, colon);
    const std::string_view value = f.substr(colon + 1);
    if (key == "platform" || key == "hint" || key == "sdk>=" || key == "sdk<=") continue;
    if (key == "crc") {
      if (value.size() != 4 || !all_hex(value)) {
        return error("crc '" + std::string(value) + "' is not 4 hexadecimal digits");
      }
      continue;
    }
    if (!known_element(key)) {
      return error("unknown element '" + std::string(key) +
                   "' (SDL's names: a, b, x, y, back, guide, start, leftstick, rightstick, "
                   "leftshoulder, rightshoulder, dpup, dpdown, dpleft, dpright, misc1, "
                   "paddle1..4, touchpad, leftx, lefty, rightx, righty, lefttrigger, "
                   "righttrigger)");
    }
    if (!valid_input(value)) {
      return error("element '" + std::string(f) + "': the input must be bN, aN, aN~ or hN.M");
    }
    ++elements;
  }
  if (elements == 0) return error("the mapping maps nothing");
  return {MappingLine::Kind::Add, {}};
}

Diagnostics load_controller_db(const std::string& path) {
  Diagnostics out;
  std::ifstream in(path);
  if (!in) {
    out.push_back({path, 0, 0, "cannot read the controller database"});
    return out;
  }
  const std::string_view platform = SDL_GetPlatform();
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    MappingLine check = check_mapping_line(line, platform);
    if (check.kind == MappingLine::Kind::Add) {
      const std::string mapping(trim(line));
      if (SDL_GameControllerAddMapping(mapping.c_str()) < 0) {
        check = error(std::string("SDL refused the mapping: ") + SDL_GetError());
      }
    }
    if (check.kind == MappingLine::Kind::Error) {
      out.push_back({path, number, 0, std::move(check.message)});
    }
  }
  return out;
}

Diagnostics check_controller_config_env() {
  Diagnostics out;
  const char* text = std::getenv("SDL_GAMECONTROLLERCONFIG");
  if (text == nullptr) return out;
  std::istringstream in{std::string(text)};
  const std::string_view platform = SDL_GetPlatform();
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    MappingLine check = check_mapping_line(line, platform);
    if (check.kind == MappingLine::Kind::Error) {
      out.push_back({"SDL_GAMECONTROLLERCONFIG", number, 0, std::move(check.message)});
    }
  }
  return out;
}

}  // namespace snake::gamepad_detail
