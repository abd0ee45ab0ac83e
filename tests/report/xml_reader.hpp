// A small strict XML reader for the report's tests: elements, quoted attributes, text, the five
// entities and numeric ones; anything else (an unclosed or mismatched tag, a bare '&' or '<', an
// unquoted or repeated attribute) throws, so a report that parses is well-formed.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace snake::testing {

struct XmlNode {
  std::string name;  ///< empty for a text node
  std::map<std::string, std::string> attrs;
  std::vector<std::unique_ptr<XmlNode>> children;
  std::string text;  ///< a text node's decoded text

  bool has(const std::string& key) const { return attrs.count(key) != 0; }
  std::string attr(const std::string& key) const {
    const auto it = attrs.find(key);
    return it == attrs.end() ? std::string() : it->second;
  }
  bool has_class(std::string_view cls) const {
    const std::string all = attr("class");
    std::size_t start = 0;
    while (start <= all.size()) {
      const std::size_t end = std::min(all.find(' ', start), all.size());
      if (std::string_view(all).substr(start, end - start) == cls) return true;
      start = end + 1;
    }
    return false;
  }
  /// All the text below this node, decoded, in document order.
  std::string all_text() const {
    std::string out = text;
    for (const auto& c : children) out += c->all_text();
    return out;
  }
  /// Every element below (not this one) for which `pred` holds, in document order.
  std::vector<const XmlNode*> find_all(const std::function<bool(const XmlNode&)>& pred) const {
    std::vector<const XmlNode*> out;
    collect(pred, out);
    return out;
  }
  std::vector<const XmlNode*> find_all(const std::string& element) const {
    return find_all([&](const XmlNode& n) { return n.name == element; });
  }
  std::vector<const XmlNode*> elements() const {
    std::vector<const XmlNode*> out;
    for (const auto& c : children)
      if (!c->name.empty()) out.push_back(c.get());
    return out;
  }

 private:
  void collect(const std::function<bool(const XmlNode&)>& pred,
               std::vector<const XmlNode*>& out) const {
    for (const auto& c : children) {
      if (c->name.empty()) continue;
      if (pred(*c)) out.push_back(c.get());
      c->collect(pred, out);
    }
  }
};

class XmlReader {
 public:
  /// The document's root element; the <!DOCTYPE> before it is skipped.
  static std::unique_ptr<XmlNode> parse(std::string_view text) {
    XmlReader r(text);
    r.skip_space();
    if (r.starts("<!DOCTYPE")) {
      r.pos_ = r.text_.find('>', r.pos_);
      if (r.pos_ == std::string_view::npos) r.fail("an unclosed DOCTYPE");
      ++r.pos_;
    }
    r.skip_space();
    auto root = r.element();
    r.skip_space();
    if (r.pos_ != r.text_.size()) r.fail("text after the root element");
    return root;
  }

 private:
  explicit XmlReader(std::string_view text) : text_(text) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML at byte " + std::to_string(pos_) + ": " + what + " near '" +
                             std::string(text_.substr(pos_ > 40 ? pos_ - 40 : 0, 80)) + "'");
  }
  bool starts(std::string_view s) const { return text_.substr(pos_, s.size()) == s; }
  void skip_space() {
    while (pos_ < text_.size() &&
           std::string_view(" \t\r\n").find(text_[pos_]) != std::string_view::npos)
      ++pos_;
  }
  static bool name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == ':' || c == '.';
  }
  std::string name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && name_char(text_[pos_])) ++pos_;
    if (pos_ == start) fail("a name expected");
    return std::string(text_.substr(start, pos_ - start));
  }
  std::string decode(std::string_view raw) const {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '<') fail("a bare '<' in text");
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string_view::npos) fail("a bare '&'");
      const std::string_view entity = raw.substr(i + 1, semi - i - 1);
      if (entity == "amp")
        out += '&';
      else if (entity == "lt")
        out += '<';
      else if (entity == "gt")
        out += '>';
      else if (entity == "quot")
        out += '"';
      else if (entity == "apos")
        out += '\'';
      else if (entity.size() > 1 && entity[0] == '#') {
        const unsigned long code = std::stoul(std::string(entity.substr(1)));
        if (code < 0x80)
          out += static_cast<char>(code);
        else
          out += "?";  // the tests need only ASCII from numeric entities
      } else {
        fail("an unknown entity &" + std::string(entity) + ";");
      }
      i = semi;
    }
    return out;
  }
  std::unique_ptr<XmlNode> element() {
    if (!starts("<")) fail("'<' expected");
    ++pos_;
    auto node = std::make_unique<XmlNode>();
    node->name = name();
    for (;;) {
      skip_space();
      if (starts("/>")) {
        pos_ += 2;
        return node;
      }
      if (starts(">")) {
        ++pos_;
        break;
      }
      const std::string key = name();
      if (!starts("=\"")) fail("attribute '" + key + "' is not =\"quoted\"");
      pos_ += 2;
      const std::size_t end = text_.find('"', pos_);
      if (end == std::string_view::npos) fail("an unclosed attribute");
      if (node->attrs.count(key) != 0) fail("attribute '" + key + "' twice");
      node->attrs[key] = decode(text_.substr(pos_, end - pos_));
      pos_ = end + 1;
    }
    for (;;) {
      if (pos_ >= text_.size()) fail("<" + node->name + "> is never closed");
      if (starts("</")) {
        pos_ += 2;
        const std::string closing = name();
        if (closing != node->name) fail("</" + closing + "> closes <" + node->name + ">");
        skip_space();
        if (!starts(">")) fail("'>' expected");
        ++pos_;
        return node;
      }
      if (starts("<!--")) {
        const std::size_t end = text_.find("-->", pos_);
        if (end == std::string_view::npos) fail("an unclosed comment");
        pos_ = end + 3;
        continue;
      }
      if (starts("<")) {
        node->children.push_back(element());
        continue;
      }
      const std::size_t end = std::min(text_.find('<', pos_), text_.size());
      auto t = std::make_unique<XmlNode>();
      t->text = decode(text_.substr(pos_, end - pos_));
      node->children.push_back(std::move(t));
      pos_ = end;
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace snake::testing
