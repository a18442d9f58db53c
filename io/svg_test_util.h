#ifndef TAGFLEET_IO_SVG_TEST_UTIL_H_
#define TAGFLEET_IO_SVG_TEST_UTIL_H_

// A small XML well-formedness check for SVG tests (header-only, test code only): tags balance,
// attribute values are quoted, text holds no raw '<' or stray '&'.

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace tagfleet::io::testing {

struct XmlSummary {
  std::string error;                         // Empty if well formed.
  std::map<std::string, int> element_count;  // Per element name.
  std::vector<std::string> texts;            // Character data of <text> elements.
};

inline bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_' || c == ':' || c == '.';
}

inline bool ValidEntities(std::string_view s) {
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '<') return false;
    if (s[i] != '&') continue;
    const size_t semi = s.find(';', i);
    if (semi == std::string_view::npos) return false;
    const std::string_view entity = s.substr(i + 1, semi - i - 1);
    if (entity != "amp" && entity != "lt" && entity != "gt" && entity != "quot" &&
        entity != "apos") {
      return false;
    }
  }
  return true;
}

inline XmlSummary CheckXml(std::string_view doc) {
  XmlSummary out;
  std::vector<std::string> stack;
  size_t i = 0;
  bool seen_root = false;
  std::string last_open;
  while (i < doc.size()) {
    if (doc[i] != '<') {
      const size_t next = doc.find('<', i);
      const std::string_view text = doc.substr(i, next - i);
      if (!ValidEntities(text)) return {"bad character data: " + std::string(text), {}, {}};
      if (!stack.empty() && stack.back() == "text" && last_open == "text") {
        out.texts.emplace_back(text);
      }
      if (stack.empty() && text.find_first_not_of(" \n\t\r") != std::string_view::npos) {
        return {"text outside the root element", {}, {}};
      }
      i = next == std::string_view::npos ? doc.size() : next;
      continue;
    }
    if (doc.substr(i, 5) == "<?xml") {
      const size_t end = doc.find("?>", i);
      if (end == std::string_view::npos) return {"unterminated declaration", {}, {}};
      i = end + 2;
      continue;
    }
    if (doc.substr(i, 4) == "<!--") {
      const size_t end = doc.find("-->", i);
      if (end == std::string_view::npos) return {"unterminated comment", {}, {}};
      i = end + 3;
      continue;
    }
    const bool closing = i + 1 < doc.size() && doc[i + 1] == '/';
    size_t j = i + (closing ? 2 : 1);
    const size_t name_start = j;
    while (j < doc.size() && IsNameChar(doc[j])) ++j;
    const std::string name(doc.substr(name_start, j - name_start));
    if (name.empty()) return {"tag without a name at " + std::to_string(i), {}, {}};
    // Attributes: name="value" pairs until '>' or '/>'.
    while (true) {
      while (j < doc.size() && (doc[j] == ' ' || doc[j] == '\n' || doc[j] == '\t')) ++j;
      if (j >= doc.size()) return {"unterminated tag " + name, {}, {}};
      if (doc[j] == '>' || (doc[j] == '/' && j + 1 < doc.size() && doc[j + 1] == '>')) break;
      if (closing) return {"attributes in closing tag " + name, {}, {}};
      const size_t attr_start = j;
      while (j < doc.size() && IsNameChar(doc[j])) ++j;
      if (j == attr_start || j + 1 >= doc.size() || doc[j] != '=' || doc[j + 1] != '"') {
        return {"malformed attribute in " + name, {}, {}};
      }
      const size_t value_end = doc.find('"', j + 2);
      if (value_end == std::string_view::npos) return {"unterminated attribute in " + name, {}, {}};
      if (!ValidEntities(doc.substr(j + 2, value_end - j - 2))) {
        return {"bad attribute value in " + name, {}, {}};
      }
      j = value_end + 1;
    }
    const bool self_closing = doc[j] == '/';
    i = j + (self_closing ? 2 : 1);
    if (closing) {
      if (stack.empty() || stack.back() != name) return {"unbalanced </" + name + ">", {}, {}};
      stack.pop_back();
      last_open.clear();
      continue;
    }
    if (stack.empty()) {
      if (seen_root) return {"second root element " + name, {}, {}};
      seen_root = true;
    }
    ++out.element_count[name];
    last_open = name;
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) return {"unclosed <" + stack.back() + ">", {}, {}};
  if (!seen_root) return {"no root element", {}, {}};
  return out;
}

}  // namespace tagfleet::io::testing

#endif  // TAGFLEET_IO_SVG_TEST_UTIL_H_
