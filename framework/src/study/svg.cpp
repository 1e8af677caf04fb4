// Minimal SVG output: enough for contour maps and scatter plots, readable in any browser.
#include "granum/study/svg.hpp"

#include <algorithm>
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

void SvgDocument::circle(double cx, double cy, double r, const std::string& fill, const std::string& stroke,
                         double stroke_width) {
  const std::string w = stroke_width != 1.0 ? fmt::format(R"( stroke-width="{}")", stroke_width) : "";
  body_ += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="{}" stroke="{}"{}/>)", cx, cy, r, fill,
                       stroke, w) + "\n";
}

void SvgDocument::text(double x, double y, const std::string& s, double size, const std::string& anchor, double rotate) {
  const std::string rot = rotate != 0 ? fmt::format(R"x( transform="rotate({} {:.1f} {:.1f})")x", rotate, x, y) : "";
  body_ += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{}" text-anchor="{}"{}>{}</text>)",
                       x, y, size, anchor, rot, svg_escape(s)) + "\n";
}

void SvgDocument::halo_text(double x, double y, const std::string& s, double size, const std::string& anchor) {
  // paint-order draws the white stroke first, so it widens the background of the glyphs, not the glyphs.
  body_ += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="{}" text-anchor="{}" )"
                       R"(stroke="white" stroke-width="3" paint-order="stroke">{}</text>)",
                       x, y, size, anchor, svg_escape(s)) + "\n";
}

void SvgDocument::begin_group(const std::string& cls, const std::string& attributes) {
  body_ += fmt::format(R"(<g class="{}"{}{}>)", svg_escape(cls), attributes.empty() ? "" : " ", attributes) + "\n";
}

void SvgDocument::end_group() { body_ += "</g>\n"; }

std::string SvgDocument::str() const {
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}">
<rect x="0" y="0" width="{0}" height="{1}" fill="white"/>
{2}</svg>
)", width_, height_, body_);
}

namespace {
// Step of about (hi - lo)/n rounded to 1, 2, 2.5 or 5 times a power of ten: tick labels stay short.
double nice_tick_step(double lo, double hi, int n) {
  const double raw = (hi - lo) / std::max(1, n);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

// Ticks first, first + step, ... up to last (within rounding), with -0 and 1e-17 residues written as 0.
std::vector<double> tick_run(double first, double last, double step) {
  std::vector<double> t;
  const long count = std::lround((last - first) / step);
  if (!(count >= 0 && count <= 1000)) return t;  // non-finite or degenerate range: no ticks rather than a hang
  for (long i = 0; i <= count; ++i) {
    const double v = first + static_cast<double>(i) * step;
    t.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return t;
}
}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int n) {
  if (!(hi > lo)) return {lo};
  const double step = nice_tick_step(lo, hi, n);
  const double first = std::ceil(lo / step - 1e-9) * step, last = std::floor(hi / step + 1e-9) * step;
  if (last < first) return {};
  return tick_run(first, last, step);
}

std::vector<double> covering_ticks(double lo, double hi, int n) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};  // nothing to scale to: a unit axis
  if (!(hi > lo)) {
    // A single value (all bars equal, or all zero): give the axis a span around it so it still has a scale.
    const double pad = lo != 0 ? 0.5 * std::abs(lo) : 0.5;
    return covering_ticks(lo - pad, hi + pad, n);
  }
  const double step = nice_tick_step(lo, hi, n);
  return tick_run(std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step, step);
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
