#pragma once
// The one SVG writer of Granum: the drum pictures of the AOR observer, the study's contour and bar plots and the
// trace's report plots all write through it, so every picture escapes its text the same way (xml_escape) and
// starts with the same header and white background.
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace granum {

// One attribute of an element: its name and its value as it should read (escaped when written).
struct SvgAttribute {
  std::string_view name;
  std::string value;
};

class SvgDocument {
public:
  SvgDocument(double width, double height);
  // Any element with the given attributes, and its text content when not empty (both escaped): for pictures that
  // tag their elements (class, data-*) so that tools and tests can find them.
  // The attributes may be a braced list, or a vector built up when some depend on the picture.
  void element(std::string_view tag, const std::vector<SvgAttribute>& attributes, std::string_view text = {});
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
  // The same with attributes given one by one (escaped), like element().
  void begin_group(std::initializer_list<SvgAttribute> attributes);
  void end_group();
  // The whole document: XML header, <svg> with the size, a white background, the body.
  std::string str() const;

private:
  double width_, height_;
  std::string body_;
};

}  // namespace granum
