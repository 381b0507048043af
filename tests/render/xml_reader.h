#pragma once
// A strict reader of the XML the SVG plots are: elements, attributes, text,
// comments and the XML declaration; the five predefined entities and
// character references. Anything else (an unescaped '<' or '&' in text or
// an attribute, an unknown entity, a tag left open or closed out of order,
// a repeated attribute, content after the root) is an error naming its
// offset. Enough to tell that a file parses, and to read back what it holds.

#include <cctype>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cot::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<XmlElement> children;
  std::string text;  // its own character data, entities decoded

  // Every element below this one (at any depth) named `element`.
  std::vector<const XmlElement*> all(const std::string& element) const {
    std::vector<const XmlElement*> found;
    for (const auto& child : children) {
      if (child.name == element) found.push_back(&child);
      for (const auto* below : child.all(element)) found.push_back(below);
    }
    return found;
  }
};

class XmlReader {
 public:
  static XmlElement parse(const std::string& text) {
    XmlReader reader(text);
    reader.skip_misc();
    if (reader.starts("<?xml")) {
      reader.skip_past("?>");
      reader.skip_misc();
    }
    XmlElement root = reader.element();
    reader.skip_misc();
    if (reader.at_ < text.size()) reader.fail("content after the root element");
    return root;
  }

 private:
  explicit XmlReader(const std::string& text) : s_(text) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML: " + what + " at offset " + std::to_string(at_));
  }
  bool starts(const char* prefix) const { return s_.compare(at_, std::char_traits<char>::length(prefix), prefix) == 0; }
  void skip_past(const char* end) {
    const auto found = s_.find(end, at_);
    if (found == std::string::npos) fail(std::string("no ") + end);
    at_ = found + std::char_traits<char>::length(end);
  }
  void skip_space() {
    while (at_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[at_]))) ++at_;
  }
  // Whitespace and comments between elements.
  void skip_misc() {
    for (skip_space(); starts("<!--"); skip_space()) skip_past("-->");
  }
  std::string name() {
    const std::size_t start = at_;
    while (at_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[at_])) || s_[at_] == '-' || s_[at_] == '_' ||
                               s_[at_] == ':' || s_[at_] == '.'))
      ++at_;
    if (at_ == start) fail("a name expected");
    return s_.substr(start, at_ - start);
  }
  // Character data up to `stop`, with entities decoded; '<' is never allowed in it.
  std::string characters(char stop) {
    std::string out;
    while (at_ < s_.size() && s_[at_] != stop) {
      const char c = s_[at_];
      if (c == '<') fail("'<' in character data");
      if (c != '&') {
        out += c;
        ++at_;
        continue;
      }
      const auto end = s_.find(';', at_);
      if (end == std::string::npos) fail("unterminated entity");
      const std::string entity = s_.substr(at_ + 1, end - at_ - 1);
      static const std::map<std::string, std::string> named = {
          {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}};
      if (named.count(entity)) {
        out += named.at(entity);
      } else if (entity.size() > 1 && entity[0] == '#') {
        const bool hex = entity[1] == 'x';
        const std::string digits = entity.substr(hex ? 2 : 1);
        if (digits.empty() ||
            digits.find_first_not_of(hex ? "0123456789abcdefABCDEF" : "0123456789") != std::string::npos)
          fail("bad character reference &" + entity + ";");
        const auto code = static_cast<std::uint32_t>(std::stoul(digits, nullptr, hex ? 16 : 10));
        if (code < 0x80)
          out += static_cast<char>(code);
        else
          out += "?";  // enough for these tests: they write none
      } else {
        fail("unknown entity &" + entity + ";");
      }
      at_ = end + 1;
    }
    return out;
  }
  XmlElement element() {
    if (!starts("<")) fail("'<' expected");
    ++at_;
    XmlElement e;
    e.name = name();
    while (true) {
      skip_space();
      if (starts("/>")) {
        at_ += 2;
        return e;
      }
      if (starts(">")) {
        ++at_;
        break;
      }
      const std::string attribute = name();
      skip_space();
      if (!starts("=")) fail("'=' expected after " + attribute);
      ++at_;
      skip_space();
      if (at_ >= s_.size() || (s_[at_] != '"' && s_[at_] != '\'')) fail("a quoted value expected for " + attribute);
      const char quote = s_[at_++];
      std::string value = characters(quote);
      if (at_ >= s_.size()) fail("unterminated value of " + attribute);
      ++at_;
      if (!e.attributes.emplace(attribute, std::move(value)).second) fail("attribute " + attribute + " repeated");
    }
    while (true) {
      e.text += characters('<');
      if (at_ >= s_.size()) fail("<" + e.name + "> is never closed");
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("</")) {
        at_ += 2;
        if (name() != e.name) fail("</...> does not close <" + e.name + ">");
        skip_space();
        if (!starts(">")) fail("'>' expected");
        ++at_;
        return e;
      } else {
        e.children.push_back(element());
      }
    }
  }

  const std::string& s_;
  std::size_t at_ = 0;
};

}  // namespace cot::test
