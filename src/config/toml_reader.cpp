// The config module's TOML plumbing: safe file reading, parsing, and strict table access.

#include "toml_reader.hpp"

#include "snake/config/file_check.hpp"
#include "snake/core/did_you_mean.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace snake::config {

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

namespace {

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

}  // namespace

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
