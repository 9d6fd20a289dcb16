// A small SVG writer: elements with escaped attributes and text, numbers
// with at most one decimal. Output is appended to one string.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

namespace palletplan::render {

// `v` with at most one decimal and no trailing ".0" ("12", "-3.5").
std::string Num(double v);
// `text` with &, <, >, " and ' escaped for XML text and attribute values.
std::string XmlEscape(std::string_view text);

struct Attr {
  std::string_view name;
  std::string value;  // unescaped; the writer escapes it
};

// A whole SVG document of `width` x `height` px: the XML declaration, the
// <svg> element with `font_family`, class "palletplan-render" and `attr`,
// then `defs` (raw markup, may be empty), a white background and `body`.
std::string SvgDocument(std::string_view body, double width, double height,
                        std::string_view font_family, const Attr& attr, std::string_view defs = "");

class SvgWriter {
 public:
  // <tag a="v" ...>
  void Open(std::string_view tag, std::initializer_list<Attr> attrs = {});
  void Close(std::string_view tag);  // </tag>
  // <tag a="v" .../>
  void Empty(std::string_view tag, std::initializer_list<Attr> attrs);
  // <text x y attrs>text</text>
  void Text(double x, double y, std::string_view text, std::initializer_list<Attr> attrs = {});
  // <title>text</title> (a tooltip for the enclosing element).
  void Title(std::string_view text);
  void Raw(std::string_view markup) { out_.append(markup); }
  std::string& str() { return out_; }

 private:
  void Attrs(std::initializer_list<Attr> attrs);
  // <tag attrs, then `end` (">\n" or "/>\n").
  void Tag(std::string_view tag, std::initializer_list<Attr> attrs, std::string_view end);
  std::string out_;
};

}  // namespace palletplan::render
