// Minimal SVG output: enough for contour maps and scatter plots, readable in any browser.
#include "granum/study/svg.hpp"

#include <cmath>

#include <fmt/format.h>

namespace granum::study {

std::string svg_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {}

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

void SvgDocument::circle(double cx, double cy, double r, const std::string& fill, const std::string& stroke) {
  body_ += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="{}" stroke="{}"/>)", cx, cy, r, fill, stroke) + "\n";
}

void SvgDocument::text(double x, double y, const std::string& s, double size, const std::string& anchor, double rotate) {
  const std::string rot = rotate != 0 ? fmt::format(R"x( transform="rotate({} {:.1f} {:.1f})")x", rotate, x, y) : "";
  body_ += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{}" text-anchor="{}"{}>{}</text>)",
                       x, y, size, anchor, rot, svg_escape(s)) + "\n";
}

std::string SvgDocument::str() const {
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}">
<rect x="0" y="0" width="{0}" height="{1}" fill="white"/>
{2}</svg>
)", width_, height_, body_);
}

std::vector<double> nice_ticks(double lo, double hi, int n) {
  std::vector<double> t;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, n);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) { step = m * mag; break; }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

void PlotFrame::draw_axes(SvgDocument& doc, const std::string& xlabel, const std::string& ylabel,
                          const std::string& title) const {
  doc.rect(left, top, width, height, "none", "black");
  for (double v : nice_ticks(x0, x1)) {
    doc.line(px(v), top + height, px(v), top + height + 5, "black");
    doc.text(px(v), top + height + 18, fmt::format("{:g}", v), 11, "middle");
  }
  for (double v : nice_ticks(y0, y1)) {
    doc.line(left - 5, py(v), left, py(v), "black");
    doc.text(left - 8, py(v) + 4, fmt::format("{:g}", v), 11, "end");
  }
  doc.text(left + width / 2, top + height + 38, xlabel, 13, "middle");
  doc.text(left - 48, top + height / 2, ylabel, 13, "middle", -90);
  doc.text(left + width / 2, top - 14, title, 14, "middle");
}

}  // namespace granum::study
