// Strict reading of TOML tables (the only toml++ user): known keys, types, ranges, finiteness.
#pragma once

// Private to the config module: the only place that sees toml++ types.

#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snake/config/loaded.hpp"
#include "snake/core/diagnostic.hpp"

namespace snake::config {

/// A file's text parsed into a TOML table, or the parse error as a diagnostic.
std::optional<toml::table> parse_toml(std::string_view text, const std::string& path,
                                      Diagnostics& diags);

/// Reads the whole file when it is a regular file of at most kMaxFileBytes (never opens a FIFO
/// in a way that blocks); otherwise adds a diagnostic saying why and returns nothing.
std::optional<std::string> read_text_file(const std::string& path, Diagnostics& diags);

/// Orders diagnostics as they appear in the file, like a compiler.
void sort_by_position(Diagnostics& diags);

/// The position of a TOML node (1-based), or 1:1 when toml++ recorded none.
struct Position {
  int line = 1;
  int column = 1;
};
Position position_of(const toml::node& node);

/// Reads the keys of one table with strict checking: each accessor records the key as known,
/// type and range errors become diagnostics at the value, and finish() reports every key that no
/// accessor asked for as unknown (with a suggestion). Problems are collected, never thrown.
class TableReader {
 public:
  /// `context` names the table in messages, e.g. "[vertical]" or "the top level".
  TableReader(const toml::table& table, std::string context, const std::string& path,
              Diagnostics& diags);

  std::optional<double> number(std::string_view key, bool required, double min, double max);
  std::optional<std::int64_t> integer(std::string_view key, bool required, std::int64_t min,
                                      std::int64_t max);
  std::optional<std::string> string(std::string_view key, bool required);
  std::optional<bool> boolean(std::string_view key, bool required);
  /// One of `choices`; anything else is an error listing them.
  std::optional<std::string> choice(std::string_view key, bool required,
                                    const std::vector<std::string>& choices);
  const toml::table* table(std::string_view key, bool required);
  /// An array of tables (`[[key]]`); nullptr when absent or not such an array.
  const toml::array* table_array(std::string_view key, bool required);
  const toml::array* array(std::string_view key, bool required);
  /// Accepts the key without reading it (a caller handles it separately).
  void allow(std::string_view key);

  /// Reports unknown keys. Call once, after every accessor.
  void finish();

  /// Adds an error located at `node`.
  void error_at(const toml::node& node, std::string message);
  /// Adds an error located at the table itself.
  void error(std::string message);
  /// Position of the value at `key` (or of the table when absent).
  Position position(std::string_view key) const;

  const toml::table& table_node() const { return table_; }
  const std::string& context() const { return context_; }

 private:
  const toml::node* lookup(std::string_view key, bool required);
  std::string where(std::string_view key) const;

  const toml::table& table_;
  std::string context_;
  const std::string& path_;
  Diagnostics& diags_;
  std::vector<std::string> known_;
};

/// Formats a number for messages without trailing zeros ("90", "0.5").
std::string format_number(double value);

/// What a node holds, for messages: "a string", "an integer", "a table"...
const char* type_name(const toml::node& node);

/// Whether `s` is a name the files use for gaits, sequences, segments and parameters: lower case
/// letters, digits and '_', starting with a letter.
bool is_identifier(std::string_view s);

/// One entry of a table, with where its key was written.
struct Entry {
  std::string_view key;
  Position key_position;
  const toml::node* node = nullptr;
};

/// The entries of `table` in the order the file wrote them (toml++ keeps keys sorted by name,
/// but a pose is applied, and parameters are listed, in file order).
std::vector<Entry> in_file_order(const toml::table& table);

/// Where the character at byte `offset` of the string value `node` was written in `source`, the
/// text `node` was parsed from: the opening delimiter, escapes ("\u00b0" is six characters for
/// two bytes) and the lines of a multi-line string are followed, so that an error found in the
/// string's value points at its character. An offset at or past the end gives the closing
/// delimiter; a node that is not a string as written gives its own position.
Position string_char_position(std::string_view source, const toml::node& node, std::size_t offset);

/// The shape every loader shares: parse `text`, let `Reader(path, diagnostics).read(doc)` build
/// the value, report problems in file order.
template <class T, class Reader>
Loaded<T> load_text_with(std::string_view text, const std::string& path) {
  Loaded<T> out;
  auto doc = parse_toml(text, path, out.diagnostics);
  if (!doc) return out;
  Reader reader(path, out.diagnostics);
  out.value = reader.read(*doc);
  sort_by_position(out.diagnostics);
  return out;
}

/// Reads `path` and hands its text to `from_text`; a file that cannot be read is a diagnostic.
template <class T>
Loaded<T> load_file_with(const std::string& path,
                         Loaded<T> (*from_text)(std::string_view, const std::string&)) {
  Loaded<T> out;
  auto text = read_text_file(path, out.diagnostics);
  if (!text) return out;
  return from_text(*text, path);
}

}  // namespace snake::config
