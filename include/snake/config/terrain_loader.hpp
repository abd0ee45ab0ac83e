#pragma once

#include <string>
#include <string_view>

#include "snake/config/loaded.hpp"
#include "snake/model/terrain.hpp"

namespace snake {

/// Loads a terrain file (robots/terrains/*.toml: `schema = 1`, `kind = "terrain"`, `name`,
/// `description`, `friction_along`, `friction_across`, all required, nothing else) strictly:
/// unknown keys (with a suggestion), wrong types and coefficients that are not finite or lie
/// outside [0.01, 3] are reported, each at its line and column. `name` is an identifier (lower
/// case letters, digits and '_'). Terrain::source_path is `path`.
Loaded<Terrain> load_terrain_file(const std::string& path);
Loaded<Terrain> load_terrain_text(std::string_view text, const std::string& path);

}  // namespace snake
