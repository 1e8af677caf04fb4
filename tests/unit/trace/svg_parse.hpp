#pragma once
// Reading back the SVG text the trace writes (granum/study/plot_frame.hpp): the elements of one <g class="..."> group
// with their attributes, and the data <-> pixel maps of a plot recovered from its tick labels, so a test can
// check what a picture shows in data units without trusting the writer's own coordinates.
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace svgparse {

struct Element {
  std::string tag;
  std::map<std::string, std::string> attr;
  std::string text;  // content of <text>
  double num(const std::string& a) const { return std::stod(attr.at(a)); }
};

// The text between <g class="cls"...> and its </g> (groups are not nested in these plots); empty if absent.
inline std::string group(const std::string& svg, const std::string& cls) {
  const std::string open = "<g class=\"" + cls + "\"";
  const auto b = svg.find(open);
  if (b == std::string::npos) return "";
  const auto e = svg.find("</g>", b);
  return svg.substr(b, e == std::string::npos ? std::string::npos : e - b);
}

inline std::vector<Element> elements(const std::string& part, const std::string& tag) {
  std::vector<Element> out;
  const std::regex el("<" + tag + "\\b([^>]*?)/?>" + (tag == "text" ? std::string("([^<]*)</text>") : std::string()));
  const std::regex at("([a-zA-Z][a-zA-Z0-9_:-]*)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(part.begin(), part.end(), el); it != std::sregex_iterator(); ++it) {
    Element e;
    e.tag = tag;
    const std::string attrs = (*it)[1];
    for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), at); a != std::sregex_iterator(); ++a)
      e.attr[(*a)[1]] = (*a)[2];
    if (tag == "text") e.text = (*it)[2];
    out.push_back(e);
  }
  return out;
}

inline bool parse_number(const std::string& s, double& v) {
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    return used == s.size();
  } catch (...) {
    return false;
  }
}

// Linear map pixel -> data from two or more ticks (pixel position, value), by least squares.
struct AxisMap {
  double a = 0, b = 0;  // value = a + b * pixel
  double value(double pixel) const { return a + b * pixel; }
  double per_pixel() const { return b; }
};
inline AxisMap fit_axis(const std::vector<std::pair<double, double>>& ticks) {
  double sp = 0, sv = 0, spp = 0, spv = 0;
  const double n = static_cast<double>(ticks.size());
  for (const auto& [p, v] : ticks) { sp += p; sv += v; spp += p * p; spv += p * v; }
  AxisMap m;
  m.b = (n * spv - sp * sv) / (n * spp - sp * sp);
  m.a = (sv - m.b * sp) / n;
  return m;
}

// The x and y maps of a study::PlotFrame drawn inside group "axes": x tick labels are centred under the frame
// (text-anchor middle, at the tick's x), y tick labels end left of it (text-anchor end, 4 px below the tick's y).
struct PlotMaps {
  AxisMap x, y;
  int x_ticks = 0, y_ticks = 0;
  double bottom = 0;  // the frame's lower edge in data units (nothing below it is drawn)
};
inline PlotMaps plot_maps(const std::string& svg) {
  std::vector<std::pair<double, double>> xs, ys;
  for (const auto& t : elements(group(svg, "axes"), "text")) {
    double v = 0;
    if (!parse_number(t.text, v) || t.attr.count("transform")) continue;
    if (t.attr.at("text-anchor") == "middle") xs.emplace_back(t.num("x"), v);
    else if (t.attr.at("text-anchor") == "end") ys.emplace_back(t.num("y") - 4.0, v);
  }
  PlotMaps m;
  m.x_ticks = static_cast<int>(xs.size());
  m.y_ticks = static_cast<int>(ys.size());
  if (xs.size() >= 2) m.x = fit_axis(xs);
  if (ys.size() >= 2) m.y = fit_axis(ys);
  const auto frame = elements(group(svg, "axes"), "rect");
  if (!frame.empty()) m.bottom = m.y.value(frame.front().num("y") + frame.front().num("height"));
  return m;
}

}  // namespace svgparse
