// Loads terrain files (robots/terrains/*.toml) into Terrains, every problem at path:line:col.
#include "snake/config/terrain_loader.hpp"

#include "friction_reader.hpp"
#include "toml_reader.hpp"

namespace snake {

namespace {

using config::TableReader;

class TerrainReader {
 public:
  TerrainReader(const std::string& path, Diagnostics& diags) : path_(path), diags_(diags) {}

  std::optional<Terrain> read(const toml::table& doc) {
    Terrain terrain;
    terrain.source_path = path_;
    TableReader r(doc, "the top level", path_, diags_);
    r.integer("schema", true, 1, 1);
    if (auto kind = r.string("kind", true); kind && *kind != "terrain") {
      r.error_at(*doc.get("kind"), "'kind' is '" + *kind +
                                       "'; a terrain file has kind = \"terrain\" (a sequence "
                                       "file has kind = \"sequence\")");
      return std::nullopt;  // what else the file holds depends on what it is
    }
    if (auto v = r.string("name", true)) {
      terrain.name = *v;
      if (!config::is_identifier(*v)) {
        r.error_at(*doc.get("name"),
                   "'name' must be lower case letters, digits and '_', starting with a letter "
                   "(the console shows it as one word)");
      }
    }
    if (auto v = r.string("description", true)) terrain.description = *v;
    if (auto v = config::read_friction(r, "friction_along", true)) terrain.friction_along = *v;
    if (auto v = config::read_friction(r, "friction_across", true)) terrain.friction_across = *v;
    r.finish();
    if (!diags_.empty()) return std::nullopt;
    return terrain;
  }

 private:
  const std::string& path_;
  Diagnostics& diags_;
};

}  // namespace

Loaded<Terrain> load_terrain_text(std::string_view text, const std::string& path) {
  return config::load_text_with<Terrain, TerrainReader>(text, path);
}

Loaded<Terrain> load_terrain_file(const std::string& path) {
  return config::load_file_with<Terrain>(path, load_terrain_text);
}

}  // namespace snake
