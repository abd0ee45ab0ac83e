// The config module's TOML plumbing: safe file reading, parsing, and strict table access.

#include "toml_reader.hpp"

#include "snake/config/file_check.hpp"
#include "snake/core/did_you_mean.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace snake::config {

namespace {

/// toml++'s "cannot redefine existing table 'bus' as array-of-tables" (or "existing array 'bus'
/// as table") says how the parser sees it; the writer of a file wrote [bus] and [[bus]] both.
std::string explain_table_clash(std::string message) {
  constexpr std::string_view kHeader = "Error while parsing table header: ";
  constexpr std::string_view kTable = "cannot redefine existing table '";
  constexpr std::string_view kArray = "cannot redefine existing array '";
  std::string_view m = message;
  if (!m.starts_with(kHeader)) return message;
  m.remove_prefix(kHeader.size());
  const bool table_first = m.starts_with(kTable);
  if (!table_first && !m.starts_with(kArray)) return message;
  static_assert(kTable.size() == kArray.size());
  m.remove_prefix(kTable.size());
  const auto quote = m.find('\'');
  if (quote == std::string_view::npos) return message;
  const std::string key(m.substr(0, quote));
  const std::string_view rest = m.substr(quote);
  if (rest != (table_first ? "' as array-of-tables" : "' as table")) return message;
  return "[" + key + "] and [[" + key + "]] cannot both appear: write one [" + key +
         "] table or [[" + key + "]] tables";
}

}  // namespace

std::optional<toml::table> parse_toml(std::string_view text, const std::string& path,
                                      Diagnostics& diags) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& err) {
    const auto& begin = err.source().begin;
    std::string message(err.description());
    // toml++ prefixes what went wrong with where it was in its grammar; the position says that.
    constexpr std::string_view kNoise = "Error while parsing key-value pair: ";
    if (message.starts_with(kNoise)) message.erase(0, kNoise.size());
    message = explain_table_clash(std::move(message));
    diags.push_back({path, begin.line > 0 ? static_cast<int>(begin.line) : 1,
                     begin.column > 0 ? static_cast<int>(begin.column) : 1, std::move(message)});
    return std::nullopt;
  }
}

std::optional<std::string> read_text_file(const std::string& path, Diagnostics& diags) {
  auto refuse = [&](std::string message) -> std::optional<std::string> {
    diags.push_back({path, 0, 0, std::move(message)});
    return std::nullopt;
  };
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer. The kind of file is
  // judged on the open descriptor, so it cannot change between the check and the read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return refuse(std::string("cannot open file: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    return refuse(std::string("cannot read file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return refuse("is a folder, not a file");
  if (S_ISFIFO(st.st_mode)) return refuse("is a FIFO (named pipe), not a regular file");
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return refuse("is a device, not a regular file");
  if (!S_ISREG(st.st_mode)) return refuse("is not a regular file");
  const std::string limit =
      "files larger than 1 MiB (" + std::to_string(kMaxFileBytes) + " bytes) are not read";
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxFileBytes) {
    return refuse("is " + std::to_string(st.st_size) + " bytes; " + limit);
  }
  // A regular file never blocks. One byte more than its size notices a file that grew; then up to
  // one byte past the limit notices one that grew too much.
  std::string text(static_cast<std::size_t>(st.st_size) + 1, '\0');
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      if (text.size() > kMaxFileBytes) break;
      text.resize(kMaxFileBytes + 1);
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      return refuse(std::string("cannot read file: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  if (got > kMaxFileBytes) return refuse("grew while being read; " + limit);
  text.resize(got);
  return text;
}

void sort_by_position(Diagnostics& diags) {
  std::stable_sort(diags.begin(), diags.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
}

Position position_of(const toml::node& node) {
  const auto& begin = node.source().begin;
  if (begin.line == 0) return {};
  return {static_cast<int>(begin.line), static_cast<int>(begin.column)};
}

const char* type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date or time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

bool is_identifier(std::string_view s) {
  if (s.empty() || !std::islower(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::islower(static_cast<unsigned char>(c)) ||
           std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

std::vector<Entry> in_file_order(const toml::table& table) {
  std::vector<Entry> out;
  for (const auto& [key, node] : table) {
    const auto& kb = key.source().begin;
    const Position p = kb.line > 0
                           ? Position{static_cast<int>(kb.line), static_cast<int>(kb.column)}
                           : position_of(node);
    out.push_back({key.str(), p, &node});
  }
  std::stable_sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) {
    return a.key_position.line != b.key_position.line
               ? a.key_position.line < b.key_position.line
               : a.key_position.column < b.key_position.column;
  });
  return out;
}

namespace {

bool is_continuation(char c) {
  return (static_cast<unsigned char>(c) & 0xC0) == 0x80;
}

/// The byte offset of a 1-based line and column (toml++ counts columns in code points and does
/// not count a byte order mark), or nothing when the text has no such place.
std::optional<std::size_t> offset_of(std::string_view text, Position p) {
  std::size_t at = 0;
  for (int line = 1; line < p.line; ++line) {
    at = text.find('\n', at);
    if (at == std::string_view::npos) return std::nullopt;
    ++at;
  }
  if (p.line == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") at += 3;
  for (int col = 1; col < p.column; ++col) {
    if (at >= text.size() || text[at] == '\n') return std::nullopt;
    ++at;
    while (at < text.size() && is_continuation(text[at])) ++at;
  }
  return at;
}

/// Bytes of the UTF-8 form of code point `cp`.
std::size_t utf8_length(unsigned long cp) {
  return cp < 0x80 ? 1 : cp < 0x800 ? 2 : cp < 0x10000 ? 3 : 4;
}

}  // namespace

Position string_char_position(std::string_view source, const toml::node& node, std::size_t offset) {
  const Position start = position_of(node);
  const auto begin = offset_of(source, start);
  if (!node.is_string() || !begin || *begin >= source.size()) return start;
  const char quote = source[*begin];
  if (quote != '"' && quote != '\'') return start;
  const bool multi_line = source.substr(*begin, 3) == std::string_view(std::string(3, quote));
  const bool literal = quote == '\'';
  const std::string_view close = multi_line ? source.substr(*begin, 3) : source.substr(*begin, 1);

  std::size_t i = *begin + close.size();
  Position at{start.line, start.column + static_cast<int>(close.size())};
  auto newline = [&] {
    ++at.line;
    at.column = 1;
  };
  // A newline right after the opening delimiter of a multi-line string is not part of it.
  if (multi_line && source.substr(i, 2) == "\r\n") {
    i += 2;
    newline();
  } else if (multi_line && i < source.size() && source[i] == '\n') {
    ++i;
    newline();
  }
  std::size_t decoded = 0;
  while (i < source.size() && decoded < offset) {
    if (source.substr(i, close.size()) == close) break;
    const char c = source[i];
    if (c == '\n') {
      ++i;
      ++decoded;
      newline();
    } else if (c == '\r') {
      ++i;  // "\r\n" is one newline in the value
    } else if (c == '\\' && !literal && i + 1 < source.size()) {
      const char e = source[i + 1];
      if (e == 'u' || e == 'U') {
        const std::size_t digits = e == 'u' ? 4 : 8;
        const unsigned long cp =
            std::strtoul(std::string(source.substr(i + 2, digits)).c_str(), nullptr, 16);
        i += 2 + digits;
        at.column += static_cast<int>(2 + digits);
        decoded += utf8_length(cp);
      } else if (multi_line && (e == ' ' || e == '\t' || e == '\r' || e == '\n')) {
        // A line-ending backslash: it and the whitespace after it up to the next text vanish.
        i += 1;
        ++at.column;
        while (i < source.size() &&
               (source[i] == ' ' || source[i] == '\t' || source[i] == '\r' || source[i] == '\n')) {
          if (source[i] == '\n') {
            newline();
          } else if (source[i] != '\r') {
            ++at.column;
          }
          ++i;
        }
      } else {
        i += 2;
        at.column += 2;
        ++decoded;
      }
    } else {
      ++i;
      ++decoded;
      ++at.column;
      while (i < source.size() && is_continuation(source[i])) {
        ++i;
        ++decoded;
      }
    }
  }
  return at;
}

std::string format_number(double value) {
  std::ostringstream ss;
  ss.precision(10);
  ss << value;
  return ss.str();
}

TableReader::TableReader(const toml::table& table, std::string context, const std::string& path,
                         Diagnostics& diags)
    : table_(table), context_(std::move(context)), path_(path), diags_(diags) {}

void TableReader::error_at(const toml::node& node, std::string message) {
  const Position p = position_of(node);
  diags_.push_back({path_, p.line, p.column, std::move(message)});
}

void TableReader::error(std::string message) {
  error_at(table_, std::move(message));
}

Position TableReader::position(std::string_view key) const {
  if (const toml::node* n = table_.get(key)) return position_of(*n);
  return position_of(table_);
}

std::string TableReader::where(std::string_view key) const {
  // Appended piece by piece: `"'" + std::string(...)` trips a false -Wrestrict in g++ 12 (PR
  // 105329).
  std::string out(1, '\'');
  out.append(key).append("' in ").append(context_);
  return out;
}

void TableReader::allow(std::string_view key) {
  known_.emplace_back(key);
}

const toml::node* TableReader::lookup(std::string_view key, bool required) {
  known_.emplace_back(key);
  const toml::node* node = table_.get(key);
  if (node == nullptr && required) error("missing key " + where(key));
  return node;
}

std::optional<double> TableReader::number(std::string_view key, bool required, double min,
                                          double max) {
  const toml::node* node = lookup(key, required);
  if (node == nullptr) return std::nullopt;
  std::optional<double> v;
  if (auto i = node->value_exact<std::int64_t>()) v = static_cast<double>(*i);
  if (auto f = node->value_exact<double>()) v = *f;
  if (!v) {
    error_at(*node, where(key) + " must be a number, not " + type_name(*node));
    return std::nullopt;
  }
  if (!std::isfinite(*v) || *v < min || *v > max) {
    error_at(*node, where(key) + " is " + format_number(*v) + ", outside [" + format_number(min) +
                        ", " + format_number(max) + "]");
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> TableReader::integer(std::string_view key, bool required,
                                                 std::int64_t min, std::int64_t max) {
  const toml::node* node = lookup(key, required);
  if (node == nullptr) return std::nullopt;
  auto v = node->value_exact<std::int64_t>();
  if (!v) {
    error_at(*node, where(key) + " must be an integer, not " + type_name(*node));
    return std::nullopt;
  }
  if (*v < min || *v > max) {
    error_at(*node, where(key) + " is " + std::to_string(*v) + ", outside [" + std::to_string(min) +
                        ", " + std::to_string(max) + "]");
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> TableReader::string(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (node == nullptr) return std::nullopt;
  auto v = node->value_exact<std::string>();
  if (!v) {
    error_at(*node, where(key) + " must be a string, not " + type_name(*node));
    return std::nullopt;
  }
  return v;
}

std::optional<bool> TableReader::boolean(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (node == nullptr) return std::nullopt;
  auto v = node->value_exact<bool>();
  if (!v) {
    error_at(*node, where(key) + " must be true or false, not " + type_name(*node));
    return std::nullopt;
  }
  return v;
}

std::optional<std::string> TableReader::choice(std::string_view key, bool required,
                                               const std::vector<std::string>& choices) {
  auto v = string(key, required);
  if (!v) return std::nullopt;
  if (std::find(choices.begin(), choices.end(), *v) != choices.end()) return v;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "'" : ", '") + c + "'";
  error_at(*table_.get(key), where(key) + " is '" + *v + "'; expected one of " + list);
  return std::nullopt;
}

const toml::table* TableReader::table(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (node == nullptr) return nullptr;
  if (!node->is_table()) {
    error_at(*node, where(key) + " must be a table, not " + type_name(*node));
    return nullptr;
  }
  return node->as_table();
}

const toml::array* TableReader::table_array(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (node == nullptr) return nullptr;
  if (!node->is_array_of_tables()) {
    error_at(*node, where(key) + " must be an array of tables ([[" + std::string(key) +
                        "]]), not " + type_name(*node));
    return nullptr;
  }
  return node->as_array();
}

const toml::array* TableReader::array(std::string_view key, bool required) {
  const toml::node* node = lookup(key, required);
  if (node == nullptr) return nullptr;
  if (!node->is_array()) {
    error_at(*node, where(key) + " must be an array, not " + type_name(*node));
    return nullptr;
  }
  return node->as_array();
}

void TableReader::finish() {
  for (const auto& [key, node] : table_) {
    const std::string_view k = key.str();
    if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
    std::string message = "unknown key '" + std::string(k) + "' in " + context_;
    std::vector<std::string> candidates(known_.begin(), known_.end());
    if (auto suggestion = snake::did_you_mean(k, candidates)) {
      message += " (did you mean '" + *suggestion + "'?)";
    }
    // The key's own position is more precise than its value's (a table header, say).
    const auto& kb = key.source().begin;
    const Position p = kb.line > 0
                           ? Position{static_cast<int>(kb.line), static_cast<int>(kb.column)}
                           : position_of(node);
    diags_.push_back({path_, p.line, p.column, std::move(message)});
  }
}

}  // namespace snake::config
