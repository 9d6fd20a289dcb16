#include "render/svg.h"

#include <cmath>
#include <cstdio>

namespace palletplan::render {

std::string Num(double v) {
  double r = std::round(v * 10) / 10;
  if (r == 0) r = 0;  // no "-0"
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.1f", r);
  std::string s(buf, n);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

std::string XmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

void SvgWriter::Attrs(std::initializer_list<Attr> attrs) {
  for (const Attr& a : attrs) {
    out_ += ' ';
    out_.append(a.name);
    out_ += "=\"";
    out_ += XmlEscape(a.value);
    out_ += '"';
  }
}

void SvgWriter::Tag(std::string_view tag, std::initializer_list<Attr> attrs, std::string_view end) {
  out_ += '<';
  out_.append(tag);
  Attrs(attrs);
  out_.append(end);
}

void SvgWriter::Open(std::string_view tag, std::initializer_list<Attr> attrs) {
  Tag(tag, attrs, ">\n");
}

void SvgWriter::Close(std::string_view tag) {
  out_ += "</";
  out_.append(tag);
  out_ += ">\n";
}

void SvgWriter::Empty(std::string_view tag, std::initializer_list<Attr> attrs) {
  Tag(tag, attrs, "/>\n");
}

void SvgWriter::Text(double x, double y, std::string_view text, std::initializer_list<Attr> attrs) {
  out_ += "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\"";
  Attrs(attrs);
  out_ += '>';
  out_ += XmlEscape(text);
  out_ += "</text>\n";
}

void SvgWriter::Title(std::string_view text) {
  out_ += "<title>";
  out_ += XmlEscape(text);
  out_ += "</title>";
}

std::string SvgDocument(std::string_view body, double width, double height,
                        std::string_view font_family, const Attr& attr, std::string_view defs) {
  SvgWriter doc;
  doc.Raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  doc.Open("svg", {{"xmlns", "http://www.w3.org/2000/svg"},
                   {"width", Num(width)},
                   {"height", Num(height)},
                   {"viewBox", "0 0 " + Num(width) + " " + Num(height)},
                   {"font-family", std::string(font_family)},
                   {"class", "palletplan-render"},
                   attr});
  doc.Raw(defs);
  doc.Empty("rect", {{"class", "background"},
                     {"width", Num(width)},
                     {"height", Num(height)},
                     {"fill", "#ffffff"}});
  doc.Raw(body);
  doc.Close("svg");
  return std::move(doc.str());
}

}  // namespace palletplan::render
