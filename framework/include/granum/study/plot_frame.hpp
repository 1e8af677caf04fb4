#pragma once
// The frame of the study's and the trace's plots (axes, ticks, labels) on the SVG writer (granum/io/svg_document.hpp).
#include <string>
#include <vector>

#include "granum/io/svg_document.hpp"

namespace granum::study {

using granum::SvgDocument;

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
