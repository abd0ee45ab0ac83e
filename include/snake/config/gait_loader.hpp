#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "snake/config/loaded.hpp"
#include "snake/gait/gait_spec.hpp"

namespace snake {

/// Loads one gait file (gaits/*.toml) strictly, with every problem located.
Loaded<GaitSpec> load_gait_file(const std::string& path);
Loaded<GaitSpec> load_gait_text(std::string_view text, const std::string& path);

/// The gaits of a directory, sorted by name.
struct GaitLibrary {
  std::vector<GaitSpec> gaits;

  const GaitSpec* find(std::string_view name) const;
  std::vector<std::string> names() const;
};

/// Loads every *.toml in `dir`; a bad file or two files with the same name are errors.
Loaded<GaitLibrary> load_gait_dir(const std::string& dir);

}  // namespace snake
