// The SVG writer: elements appended to a body, wrapped in the header and background by str().
#include "granum/io/svg_document.hpp"

#include <fmt/format.h>

#include "granum/io/xml.hpp"

namespace granum {

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {}

namespace {
template <class Attributes>
void append_attributes(std::string& to, const Attributes& attributes) {
  for (const SvgAttribute& a : attributes) {
    to += ' ';
    to += a.name;
    to += "=\"";
    to += xml_escape(a.value);
    to += '"';
  }
}
}  // namespace

void SvgDocument::element(std::string_view tag, const std::vector<SvgAttribute>& attributes, std::string_view text) {
  body_ += '<';
  body_ += tag;
  append_attributes(body_, attributes);
  if (text.empty()) {
    body_ += "/>\n";
    return;
  }
  body_ += '>';
  body_ += xml_escape(text);
  body_ += "</";
  body_ += tag;
  body_ += ">\n";
}

void SvgDocument::rect(double x, double y, double w, double h, const std::string& fill, const std::string& stroke) {
  body_ += fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="{}" stroke="{}"/>)", x, y,
                       w, h, fill, stroke) + "\n";
}

void SvgDocument::line(double x1, double y1, double x2, double y2, const std::string& stroke, double width,
                       const std::string& dash) {
  body_ += fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="{}" stroke-width="{}"{}/>)",
                       x1, y1, x2, y2, stroke, width, dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + "\n";
}

void SvgDocument::polyline(const std::vector<Eigen::Vector2d>& pts, const std::string& stroke, double width) {
  if (pts.size() < 2) return;
  std::string p;
  for (const auto& q : pts) p += fmt::format("{:.1f},{:.1f} ", q.x(), q.y());
  body_ += fmt::format(R"(<polyline points="{}" fill="none" stroke="{}" stroke-width="{}"/>)", p, stroke, width) + "\n";
}

void SvgDocument::circle(double cx, double cy, double r, const std::string& fill, const std::string& stroke,
                         double stroke_width) {
  const std::string w = stroke_width != 1.0 ? fmt::format(R"( stroke-width="{}")", stroke_width) : "";
  body_ += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="{}" stroke="{}"{}/>)", cx, cy, r, fill,
                       stroke, w) + "\n";
}

void SvgDocument::text(double x, double y, const std::string& s, double size, const std::string& anchor, double rotate) {
  const std::string rot = rotate != 0 ? fmt::format(R"x( transform="rotate({} {:.1f} {:.1f})")x", rotate, x, y) : "";
  body_ += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{}" text-anchor="{}"{}>{}</text>)",
                       x, y, size, anchor, rot, xml_escape(s)) + "\n";
}

void SvgDocument::halo_text(double x, double y, const std::string& s, double size, const std::string& anchor) {
  // paint-order draws the white stroke first, so it widens the background of the glyphs, not the glyphs.
  body_ += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{}" text-anchor="{}" )"
                       R"(stroke="white" stroke-width="3" paint-order="stroke">{}</text>)",
                       x, y, size, anchor, xml_escape(s)) + "\n";
}

void SvgDocument::begin_group(const std::string& cls, const std::string& attributes) {
  body_ += fmt::format(R"(<g class="{}"{}{}>)", xml_escape(cls), attributes.empty() ? "" : " ", attributes) + "\n";
}

void SvgDocument::begin_group(std::initializer_list<SvgAttribute> attributes) {
  body_ += "<g";
  append_attributes(body_, attributes);
  body_ += ">\n";
}

void SvgDocument::end_group() { body_ += "</g>\n"; }

std::string SvgDocument::str() const {
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}">
<rect x="0" y="0" width="{0}" height="{1}" fill="white"/>
{2}</svg>
)", width_, height_, body_);
}

}  // namespace granum
