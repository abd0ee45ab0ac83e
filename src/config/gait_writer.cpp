// Rewrites a gait file's text with new parameter values, edited in place, keeping the rest.
#include "snake/config/gait_writer.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>

#include "snake/config/gait_loader.hpp"
#include "snake/gait/gait_params.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

constexpr std::string_view kBom = "\xEF\xBB\xBF";
constexpr std::string_view kNotePrefix = "# tuned from ";

/// One replacement of source text: `length` bytes at `offset` become `text` (0: an insertion).
struct Edit {
  std::size_t offset = 0;
  std::size_t length = 0;
  std::string text;
};

/// The shortest decimal text that parses back to `value` (std::to_chars' round-trip guarantee).
std::string shortest(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

/// Byte offsets of a text's lines, to turn the parser's line:column into an offset.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text) : text_(text) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts_.push_back(i + 1);
    }
  }

  /// The offset of a 1-based line and column; toml++ counts columns in code points and does not
  /// count a byte order mark.
  std::optional<std::size_t> offset(const toml::source_position& pos) const {
    if (pos.line == 0 || pos.column == 0 || pos.line > starts_.size()) return std::nullopt;
    std::size_t at = starts_[pos.line - 1];
    if (pos.line == 1 && text_.substr(0, kBom.size()) == kBom) at += kBom.size();
    for (std::size_t col = 1; col < pos.column; ++col) {
      if (at >= text_.size() || text_[at] == '\n') return std::nullopt;
      ++at;  // past the code point's lead byte, then its continuation bytes
      while (at < text_.size() && (static_cast<unsigned char>(text_[at]) & 0xC0) == 0x80) ++at;
    }
    return at;
  }

  /// The offset just past the end of the line holding `offset` (past its '\n'), and whether the
  /// line ends in "\r\n".
  std::pair<std::size_t, bool> next_line(std::size_t offset) const {
    const std::size_t nl = text_.find('\n', offset);
    if (nl == std::string_view::npos) return {text_.size(), false};
    return {nl + 1, nl > 0 && text_[nl - 1] == '\r'};
  }

  std::size_t line_start(std::size_t offset) const {
    const std::size_t nl = offset == 0 ? std::string_view::npos : text_.rfind('\n', offset - 1);
    return nl == std::string_view::npos ? 0 : nl + 1;
  }

 private:
  std::string_view text_;
  std::vector<std::size_t> starts_;
};

/// The length of the number literal at `offset`. After a TOML value comes whitespace, a comment,
/// a newline, ',', ']' or '}', none of which can be part of a number (digits, letters of inf,
/// nan, exponents and 0x/0o/0b forms, '_', '+', '-', '.'), so the literal is the longest run of
/// those. The end toml++ reports is not used: it is not reliable in 3.3.
std::size_t number_length(std::string_view text, std::size_t offset) {
  std::size_t end = offset;
  while (end < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[end]);
    if (!(std::isalnum(c) || c == '_' || c == '+' || c == '-' || c == '.')) break;
    ++end;
  }
  return end - offset;
}

/// The length of the string literal at `offset` (any of TOML's four forms), or nothing when the
/// text there is not one.
std::optional<std::size_t> string_length(std::string_view text, std::size_t offset) {
  const std::string_view rest = text.substr(offset);
  for (std::string_view triple : {std::string_view(R"(""")"), std::string_view("'''")}) {
    if (!rest.starts_with(triple)) continue;
    std::size_t close = rest.find(triple, 3);
    while (close != std::string_view::npos && triple[0] == '"' && rest[close - 1] == '\\') {
      close = rest.find(triple, close + 1);
    }
    if (close == std::string_view::npos) return std::nullopt;
    // A closing delimiter may carry up to two more quotes that belong to the string.
    std::size_t end = close + 3;
    while (end < rest.size() && end < close + 5 && rest[end] == triple[0]) ++end;
    return end;
  }
  if (rest.starts_with('\'')) {
    const std::size_t close = rest.find('\'', 1);
    return close == std::string_view::npos ? std::nullopt : std::optional(close + 1);
  }
  if (rest.starts_with('"')) {
    for (std::size_t i = 1; i < rest.size(); ++i) {
      if (rest[i] == '\\') {
        ++i;
      } else if (rest[i] == '"') {
        return i + 1;
      } else if (rest[i] == '\n') {
        break;
      }
    }
  }
  return std::nullopt;
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

const toml::table* table_at(const toml::node* node) {
  return node != nullptr ? node->as_table() : nullptr;
}

/// The table holding a parameter's value and the value's key, following the loader's mapping
/// of file keys to paths (see gait_loader.cpp and gait_params()).
std::pair<const toml::table*, std::string_view> locate(const toml::table& doc,
                                                       std::string_view path) {
  const std::vector<std::string_view> parts = split_path(path);
  const std::string_view head = parts[0];
  if ((head == "vertical" || head == "lateral") && parts.size() == 2) {
    return {table_at(doc.get(head)), parts[1]};
  }
  if ((head == "vertical" || head == "lateral") && parts.size() == 3 &&
      parts[1].starts_with("component")) {
    const std::string_view digits = parts[1].substr(std::string_view("component").size());
    std::size_t k = 0;
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), k);
    const toml::table* axis = table_at(doc.get(head));
    const toml::node* comps = axis != nullptr ? axis->get("component") : nullptr;
    const toml::array* arr = comps != nullptr ? comps->as_array() : nullptr;
    if (r.ec != std::errc() || r.ptr != digits.data() + digits.size() || k == 0 || arr == nullptr) {
      return {nullptr, {}};
    }
    return {table_at(arr->get(k - 1)), parts[2]};
  }
  if (head == "corner_bend" && parts.size() == 2) return {table_at(doc.get(head)), parts[1]};
  if (parts.size() == 3) {
    const toml::node* segs = doc.get("segment");
    const toml::array* arr = segs != nullptr ? segs->as_array() : nullptr;
    if (arr == nullptr) return {nullptr, {}};
    for (const toml::node& seg : *arr) {
      const toml::table* t = seg.as_table();
      if (t == nullptr || t->get("name") == nullptr) continue;
      if (t->get("name")->value_or(std::string_view()) != head) continue;
      return {table_at(t->get(parts[1])), parts[2]};
    }
  }
  return {nullptr, {}};
}

std::optional<double> number_of(const toml::node& node) {
  if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);
  if (auto f = node.value_exact<double>()) return *f;
  return std::nullopt;
}

bool same_double(double a, double b) {
  return a == b && std::signbit(a) == std::signbit(b);
}

std::string where(std::string_view source_name, const toml::node& node) {
  const auto& p = node.source().begin;
  return std::string(source_name) + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
}

/// Builds the edits; returns an error message, or nothing on success.
class EditPlanner {
 public:
  EditPlanner(std::string_view text, std::string_view source_name, const toml::table& doc)
      : text_(text), source_name_(source_name), lines_(text), doc_(doc) {}

  std::optional<std::string> set_number(std::string_view path, double value) {
    const auto [table, key] = locate(doc_, path);
    if (table == nullptr) return "cannot find the table of '" + std::string(path) + "'";
    if (const toml::node* node = table->get(key)) return replace_number(path, *node, value);
    return append_key(path, *table, key, value);
  }

  std::optional<std::string> set_name(std::string_view name, std::string_view note) {
    const toml::node* node = doc_.get("name");
    const auto at = node != nullptr ? lines_.offset(node->source().begin) : std::nullopt;
    const auto length = at ? string_length(text_, *at) : std::nullopt;
    if (!length) return "cannot find the text of 'name'";
    edits_.push_back({*at, *length, quoted(name)});
    if (note.empty()) return std::nullopt;
    // The note goes on its own line after the name's line (after any comment there), where a
    // comment is always valid TOML; an earlier tuning note there is replaced, not stacked.
    auto [next, crlf] = lines_.next_line(*at + *length);
    const std::string eol = crlf ? "\r\n" : "\n";
    std::string line = std::string("# ") + std::string(note);
    if (text_.substr(next).starts_with(kNotePrefix)) {
      const std::size_t nl = text_.find('\n', next);
      std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
      if (end > next && text_[end - 1] == '\r') --end;
      edits_.push_back({next, end - next, line});
    } else if (next == text_.size() && !text_.ends_with('\n')) {
      edits_.push_back({next, 0, eol + line + eol});
    } else {
      edits_.push_back({next, 0, line + eol});
    }
    return std::nullopt;
  }

  /// The text with every edit applied (edits never overlap: each is a different node).
  std::string apply() {
    std::sort(edits_.begin(), edits_.end(),
              [](const Edit& a, const Edit& b) { return a.offset < b.offset; });
    std::string out;
    std::size_t at = 0;
    for (const Edit& e : edits_) {
      out.append(text_.substr(at, e.offset - at));
      out += e.text;
      at = e.offset + e.length;
    }
    out.append(text_.substr(at));
    return out;
  }

 private:
  std::optional<std::string> replace_number(std::string_view path, const toml::node& node,
                                            double value) {
    const auto old = number_of(node);
    const auto at = lines_.offset(node.source().begin);
    if (!old || !at) return "cannot find the value of '" + std::string(path) + "'";
    const std::size_t length = number_length(text_, *at);
    // The position is trusted only when the literal found there reads back as the node's value.
    const std::string probe = "v = " + std::string(text_.substr(*at, length));
    Diagnostics ignored;
    const std::optional<toml::table> parsed = config::parse_toml(probe, "", ignored);
    const toml::node* back = parsed ? parsed->get("v") : nullptr;
    const auto back_value = back != nullptr ? number_of(*back) : std::nullopt;
    if (!back_value || !same_double(*back_value, *old)) {
      return "the value of '" + std::string(path) + "' at " + where(source_name_, node) +
             " is not where the parser says";
    }
    edits_.push_back({*at, length, toml_number_text(value, node.is_integer())});
    return std::nullopt;
  }

  /// A key the file leaves at its default (a profile scale): a new line after the table's last
  /// number, indented like it; in an inline table, ", key = value" after that number.
  std::optional<std::string> append_key(std::string_view path, const toml::table& table,
                                        std::string_view key, double value) {
    const toml::node* last = nullptr;
    std::size_t last_at = 0;
    for (const auto& [k, node] : table) {
      const auto at = lines_.offset(node.source().begin);
      if (!number_of(node) || !at) continue;
      if (last == nullptr || *at > last_at) last = &node, last_at = *at;
    }
    if (last == nullptr) {
      return "cannot add '" + std::string(path) + "': its table has no number to add it after";
    }
    const std::string assignment = std::string(key) + " = " + toml_number_text(value);
    if (table.is_inline()) {
      edits_.push_back({last_at + number_length(text_, last_at), 0, ", " + assignment});
      return std::nullopt;
    }
    const std::size_t start = lines_.line_start(last_at);
    std::size_t indent = start;
    while (indent < text_.size() && (text_[indent] == ' ' || text_[indent] == '\t')) ++indent;
    const auto [next, crlf] = lines_.next_line(last_at);
    const std::string eol = crlf ? "\r\n" : "\n";
    std::string line = std::string(text_.substr(start, indent - start)) + assignment;
    if (next == text_.size() && !text_.ends_with('\n')) {
      edits_.push_back({next, 0, eol + line});
    } else {
      edits_.push_back({next, 0, line + eol});
    }
    return std::nullopt;
  }

  std::string_view text_;
  std::string_view source_name_;
  LineIndex lines_;
  const toml::table& doc_;
  std::vector<Edit> edits_;
};

std::string first_problem(const Diagnostics& diags) {
  return diags.empty() ? std::string("it does not load") : format_diagnostic(diags.front());
}

GaitRewrite fail(std::string message) {
  GaitRewrite out;
  out.error = std::move(message);
  return out;
}

}  // namespace

std::string toml_number_text(double value, bool as_integer) {
  constexpr double kExactInteger = 9007199254740992.0;  // 2^53
  if (as_integer && std::isfinite(value) && value == std::trunc(value) &&
      std::fabs(value) <= kExactInteger && !(value == 0.0 && std::signbit(value))) {
    return std::to_string(static_cast<std::int64_t>(value));
  }
  std::string s = shortest(value);
  // "35" is an integer in TOML; the file's float stays a float.
  if (s.find_first_of(".eEin") == std::string::npos) s += ".0";
  return s;
}

GaitRewrite rewrite_gait_text(std::string_view source_text, std::string_view source_name,
                              std::span<const std::string> param_paths,
                              std::span<const double> values, std::string_view new_name,
                              std::string_view note) {
  const std::string name(source_name);
  if (param_paths.size() != values.size()) {
    return fail(std::to_string(param_paths.size()) + " parameter paths for " +
                std::to_string(values.size()) + " values");
  }
  Loaded<GaitSpec> loaded = load_gait_text(source_text, name);
  if (!loaded.ok()) return fail(name + " does not load: " + first_problem(loaded.diagnostics));
  GaitSpec file = std::move(*loaded.value);

  // The values wanted: the file's, with the given ones in their place (the last of a repeat).
  std::map<std::string, double> wanted;
  for (ParamRef& p : gait_params(file)) wanted[p.path] = *p.value;
  std::map<std::string, double> given;
  for (std::size_t i = 0; i < param_paths.size(); ++i) {
    if (!wanted.contains(param_paths[i])) {
      return fail("'" + param_paths[i] + "' is not a parameter of " + name +
                  " (was the file changed since it was loaded?)");
    }
    if (!std::isfinite(values[i])) {
      return fail("'" + param_paths[i] + "' is " + shortest(values[i]) + "; not saved");
    }
    given[param_paths[i]] = values[i];
  }

  Diagnostics diags;
  const std::optional<toml::table> doc = config::parse_toml(source_text, name, diags);
  if (!doc) return fail(name + " does not parse: " + first_problem(diags));
  EditPlanner planner(source_text, source_name, *doc);
  GaitRewrite out;
  // In gait_params() order, so the log lists changes as the console lists parameters.
  for (ParamRef& p : gait_params(file)) {
    const auto it = given.find(p.path);
    if (it == given.end() || same_double(it->second, *p.value)) continue;
    if (auto error = planner.set_number(p.path, it->second)) return fail(*error);
    out.changes.push_back(p.path + " " + shortest(*p.value) + " -> " + shortest(it->second));
    wanted[p.path] = it->second;
  }
  if (auto error = planner.set_name(new_name, note)) return fail(*error);
  out.text = planner.apply();

  // The proof: the new text loads, under the new name, with exactly the values asked for.
  Loaded<GaitSpec> again = load_gait_text(out.text, name);
  if (!again.ok()) {
    return fail("the saved gait would not load: " + first_problem(again.diagnostics));
  }
  if (again.value->name != new_name) {
    return fail("the saved gait would be named '" + again.value->name + "', not '" +
                std::string(new_name) + "'");
  }
  const std::vector<ParamRef> reloaded = gait_params(*again.value);
  if (reloaded.size() != wanted.size()) return fail("the saved gait has other parameters");
  for (const ParamRef& p : reloaded) {
    const auto it = wanted.find(p.path);
    if (it == wanted.end() || !same_double(it->second, *p.value)) {
      return fail("the saved gait would read '" + p.path + "' as " + shortest(*p.value));
    }
  }
  return out;
}

}  // namespace snake
