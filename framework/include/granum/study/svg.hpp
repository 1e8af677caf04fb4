#pragma once
// A tiny self-contained SVG writer (no dependencies) and the study plots built on it.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace granum::study {

class SvgDocument {
public:
  SvgDocument(double width, double height);
  void rect(double x, double y, double w, double h, const std::string& fill, const std::string& stroke = "none");
  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1.0,
            const std::string& dash = "");
  void polyline(const std::vector<Eigen::Vector2d>& pts, const std::string& stroke, double width = 1.0);
  void circle(double cx, double cy, double r, const std::string& fill, const std::string& stroke = "none",
              double stroke_width = 1.0);
  // anchor: "start", "middle" or "end"; rotate in degrees about the anchor point.
  void text(double x, double y, const std::string& s, double size = 12, const std::string& anchor = "start",
            double rotate = 0);
  // Text with a white outline under the glyphs: stays readable on top of a colour map or lines.
  void halo_text(double x, double y, const std::string& s, double size = 12, const std::string& anchor = "start");
  // <g class="..."> ... </g>: names a part of the picture (colour bar, axis, marker) for readers and tests;
  // attributes (raw SVG, e.g. shape-rendering="crispEdges") apply to everything in the group.
  void begin_group(const std::string& cls, const std::string& attributes = "");
  void end_group();
  std::string str() const;

private:
  double width_, height_;
  std::string body_;
};

// XML-escapes &, <, >, " in text content.
std::string svg_escape(const std::string& s);

// Linear map from data coordinates to a plot rectangle with axes, ticks and labels.
struct PlotFrame {
  double x0, x1, y0, y1;                 // data ranges
  double left = 70, top = 40, width = 480, height = 400;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
  void draw_axes(SvgDocument& doc, const std::string& xlabel, const std::string& ylabel, const std::string& title) const;
};

// "Nice" tick values inside [lo, hi] (about n of them).
std::vector<double> nice_ticks(double lo, double hi, int n = 6);
// Nice ticks from one at or below lo to one at or above hi: an axis ending on them shows every value of [lo, hi].
std::vector<double> covering_ticks(double lo, double hi, int n = 6);

}  // namespace granum::study
