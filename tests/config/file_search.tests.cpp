// Where relative files are found: the current folder, the user's folder, the installed share
// folder, and the source tree only for a binary without one; and layered gait folders.

#include "snake/config/file_search.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "../temp_dir.hpp"
#include "snake/config/gait_loader.hpp"

using namespace snake;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

/// A fake installation in `root`: PREFIX/bin/snake-console, PREFIX/share/snake-console, a home
/// with a user folder and a source tree.
struct Layout {
  test::TempDir root{"snake-search"};
  fs::path prefix = root.path / "prefix";
  fs::path share = prefix / "share" / "snake-console";
  fs::path home = root.path / "home";
  fs::path user = home / ".config" / "snake-console";
  fs::path source = root.path / "src";

  SearchInputs inputs() const {
    SearchInputs in;
    in.home = home.string();
    in.executable = (prefix / "bin" / "snake-console").string();
    in.data_from_bin = "../share/snake-console";
    in.source_dir = source.string();
    return in;
  }
};

}  // namespace

TEST_CASE("the user's folder follows XDG_CONFIG_HOME, else ~/.config", "[file_search]") {
  SearchInputs in;
  in.home = "/home/op";
  CHECK(user_config_dir(in) == "/home/op/.config/snake-console");
  in.xdg_config_home = "/etc/xdg-op";
  CHECK(user_config_dir(in) == "/etc/xdg-op/snake-console");
  in.xdg_config_home = "relative/config";  // the specification says to ignore it
  CHECK(user_config_dir(in) == "/home/op/.config/snake-console");
  in.home.clear();
  CHECK(user_config_dir(in).empty());
}

TEST_CASE("an installed binary reads its share folder and never the source tree", "[file_search]") {
  Layout l;
  write(l.share / "robots" / "snake16.toml", "shipped");
  write(l.source / "robots" / "snake16.toml", "source");
  std::vector<SearchFolder> folders = search_folders(l.inputs());
  REQUIRE(folders.size() == 2);  // no user folder yet
  CHECK(folders[0].origin == FileOrigin::Here);
  CHECK(folders[1].path == l.share.string());
  CHECK(folders[1].origin == FileOrigin::Shipped);
  auto found = find_file(folders, "robots/snake16.toml");
  REQUIRE(found);
  CHECK(found->path == (l.share / "robots" / "snake16.toml").string());
  CHECK(std::string(origin_word(found->origin)) == "shipped");

  // The user's own file of the same name wins over the shipped one.
  write(l.user / "robots" / "snake16.toml", "mine");
  folders = search_folders(l.inputs());
  REQUIRE(folders.size() == 3);
  CHECK(folders[1].origin == FileOrigin::User);
  found = find_file(folders, "robots/snake16.toml");
  REQUIRE(found);
  CHECK(found->origin == FileOrigin::User);
  CHECK_FALSE(find_file(folders, "robots/nothing.toml"));
}

TEST_CASE("a binary in its build tree falls back to the source tree", "[file_search]") {
  Layout l;
  write(l.source / "keymaps" / "vim.toml", "source");
  SearchInputs in = l.inputs();
  in.executable = (l.root.path / "build" / "snake-console").string();
  const std::vector<SearchFolder> folders = search_folders(in);
  REQUIRE(folders.size() == 2);
  CHECK(folders[1].origin == FileOrigin::SourceTree);
  const auto found = find_file(folders, "keymaps/vim.toml");
  REQUIRE(found);
  CHECK(found->origin == FileOrigin::SourceTree);
}

TEST_CASE("absolute paths are taken as given, bare names are shipped files", "[file_search]") {
  Layout l;
  write(l.root.path / "mine.toml", "x");
  const auto found = find_file(search_folders(l.inputs()), (l.root.path / "mine.toml").string());
  REQUIRE(found);
  CHECK(found->origin == FileOrigin::Given);
  CHECK_FALSE(find_file(search_folders(l.inputs()), (l.root.path / "none.toml").string()));
  CHECK(named_file("snake16", "robots") == "robots/snake16.toml");
  CHECK(named_file("vim", "keymaps") == "keymaps/vim.toml");
  CHECK(named_file("my.toml", "keymaps") == "my.toml");
  CHECK(named_file("lab/robot", "robots") == "lab/robot");
}

TEST_CASE("listing a kind: each name once, from the folder that wins", "[file_search]") {
  Layout l;
  write(l.share / "keymaps" / "default.toml", "");
  write(l.share / "keymaps" / "vim.toml", "");
  write(l.user / "keymaps" / "vim.toml", "");
  write(l.user / "keymaps" / "lab.toml", "");
  write(l.user / "keymaps" / "notes.txt", "");
  const std::vector<ListedFile> listed = list_files(search_folders(l.inputs()), "keymaps");
  REQUIRE(listed.size() == 3);
  CHECK(listed[0].name == "default");
  CHECK(listed[0].origin == FileOrigin::Shipped);
  CHECK(listed[1].name == "lab");
  CHECK(listed[1].origin == FileOrigin::User);
  CHECK(listed[2].name == "vim");
  CHECK(listed[2].origin == FileOrigin::User);
  CHECK(listed[2].path == (l.user / "keymaps" / "vim.toml").string());
}

TEST_CASE("layered gait folders: a later folder's gait hides the earlier one of its name",
          "[file_search][gait_folders]") {
  test::TempDir dir("snake-gaits");
  const fs::path shipped = dir.path / "shipped";
  const fs::path user = dir.path / "user";
  fs::create_directories(shipped);
  fs::create_directories(user);
  for (const char* name : {"sidewinding", "rolling", "linear_progression", "stairs"}) {
    fs::copy_file(fs::path(SNAKE_SOURCE_DIR) / "gaits" / (std::string(name) + ".toml"),
                  shipped / (std::string(name) + ".toml"));
  }
  // The user's sidewinding: the shipped one with another description.
  std::ifstream in(fs::path(SNAKE_SOURCE_DIR) / "gaits" / "sidewinding.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("description = \"");
  REQUIRE(at != std::string::npos);
  text.insert(at + 15, "MINE ");
  write(user / "sidewinding.toml", text);

  const Loaded<GaitLibrary> lib =
      load_gait_folders({{shipped.string(), "shipped", false},
                         {user.string(), "user", false},
                         {(dir.path / "absent").string(), "here", false}});
  REQUIRE(lib.ok());
  const GaitSpec* side = lib.value->find("sidewinding");
  REQUIRE(side != nullptr);
  CHECK(side->origin == "user");
  CHECK(side->source_path == (user / "sidewinding.toml").string());
  CHECK_THAT(side->description, Catch::StartsWith("MINE "));
  CHECK(lib.value->find("rolling")->origin == "shipped");
  CHECK(lib.value->gaits.size() == 3);  // one sidewinding, not two
  REQUIRE(lib.value->overridden.size() == 1);
  CHECK_THAT(lib.value->overridden[0],
             Catch::Contains("user sidewinding") && Catch::Contains("hides shipped"));
  REQUIRE(lib.value->folders.size() == 2);  // the absent one is not listed
  CHECK(lib.value->find_sequence("stairs")->origin == "shipped");
}

TEST_CASE("layered gait folders: a required folder must exist, a bad user file is an error",
          "[file_search][gait_folders]") {
  test::TempDir dir("snake-gaits");
  const Loaded<GaitLibrary> missing =
      load_gait_folders({{(dir.path / "none").string(), "given", true}});
  REQUIRE_FALSE(missing.ok());
  CHECK(format_diagnostic(missing.diagnostics.at(0)) ==
        (dir.path / "none").string() + ": error: not a directory of gait files");
  const Loaded<GaitLibrary> nothing =
      load_gait_folders({{(dir.path / "none").string(), "user", false}});
  REQUIRE_FALSE(nothing.ok());
  CHECK_THAT(format_diagnostic(nothing.diagnostics.at(0)),
             Catch::Contains("no gait files (*.toml) in any of"));
  write(dir.path / "user" / "broken.toml", "name = \n");
  const Loaded<GaitLibrary> broken =
      load_gait_folders({{(fs::path(SNAKE_SOURCE_DIR) / "gaits").string(), "shipped", false},
                         {(dir.path / "user").string(), "user", false}});
  REQUIRE_FALSE(broken.ok());
  CHECK_THAT(format_diagnostic(broken.diagnostics.at(0)),
             Catch::StartsWith((dir.path / "user" / "broken.toml").string() + ":1:"));
}
