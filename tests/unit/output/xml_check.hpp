#pragma once
// A small strict XML parser for the tests: well-formedness (nesting, quoted unique attributes, valid entities, one
// root, nothing after it) and a tree to check structure and values. Throws std::runtime_error with the offset.
#include <cctype>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace granum::test {

struct XmlNode {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<XmlNode> children;
  std::string text;  // concatenated, entities decoded

  std::vector<const XmlNode*> find_all(std::string_view tag) const {
    std::vector<const XmlNode*> out;
    collect(tag, out);
    return out;
  }
  void collect(std::string_view tag, std::vector<const XmlNode*>& out) const {
    for (const XmlNode& c : children) {
      if (c.name == tag) out.push_back(&c);
      c.collect(tag, out);
    }
  }
};

class XmlParser {
 public:
  explicit XmlParser(std::string_view s) : s_(s) {}
  XmlNode parse() {
    skip_ws();
    if (starts("<?xml")) {
      const auto e = s_.find("?>", i_);
      if (e == std::string_view::npos) fail("unterminated XML declaration");
      i_ = e + 2;
    }
    skip_misc();
    XmlNode root = element();
    skip_misc();
    if (i_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML error at offset " + std::to_string(i_) + ": " + what);
  }
  bool starts(std::string_view p) const { return s_.substr(i_, p.size()) == p; }
  void skip_ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void skip_misc() {
    while (true) {
      skip_ws();
      if (starts("<!--")) {
        const auto e = s_.find("-->", i_);
        if (e == std::string_view::npos) fail("unterminated comment");
        i_ = e + 3;
      } else {
        return;
      }
    }
  }
  std::string name() {
    const std::size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '-' ||
                              s_[i_] == ':' || s_[i_] == '.'))
      ++i_;
    if (b == i_) fail("expected a name");
    return std::string(s_.substr(b, i_ - b));
  }
  std::string decode(std::string_view raw) const {
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') fail("'<' in text or attribute");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const auto e = raw.find(';', k);
      if (e == std::string_view::npos) fail("bare '&'");
      const std::string_view ent = raw.substr(k + 1, e - k - 1);
      if (ent == "amp") out += '&';
      else if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else if (!ent.empty() && ent[0] == '#') out += '?';
      else fail("unknown entity &" + std::string(ent) + ";");
      k = e;
    }
    return out;
  }
  XmlNode element() {
    if (!starts("<")) fail("expected '<'");
    ++i_;
    XmlNode n;
    n.name = name();
    while (true) {
      skip_ws();
      if (starts("/>")) {
        i_ += 2;
        return n;
      }
      if (starts(">")) {
        ++i_;
        break;
      }
      const std::string a = name();
      skip_ws();
      if (!starts("=")) fail("attribute without '='");
      ++i_;
      skip_ws();
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) fail("unquoted attribute value");
      const char q = s_[i_++];
      const auto e = s_.find(q, i_);
      if (e == std::string_view::npos) fail("unterminated attribute");
      if (n.attrs.count(a)) fail("duplicate attribute " + a);
      n.attrs[a] = decode(s_.substr(i_, e - i_));
      i_ = e + 1;
    }
    while (true) {
      const auto lt = s_.find('<', i_);
      if (lt == std::string_view::npos) fail("unterminated element " + n.name);
      n.text += decode(s_.substr(i_, lt - i_));
      i_ = lt;
      if (starts("</")) {
        i_ += 2;
        if (name() != n.name) fail("mismatched closing tag for " + n.name);
        skip_ws();
        if (!starts(">")) fail("expected '>'");
        ++i_;
        return n;
      }
      if (starts("<!--")) {
        skip_misc();
        continue;
      }
      n.children.push_back(element());
    }
  }
  std::string_view s_;
  std::size_t i_ = 0;
};

inline XmlNode parse_xml(std::string_view s) { return XmlParser(s).parse(); }

}  // namespace granum::test
