// The study plots read back from their SVG text: the contour's colour bar (ticks over the plotted range, at the
// right heights, with the response and unit), a reference point at its pixel position with its label, and bar
// charts whose value axis reaches past the largest bar.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "granum/study/model_terms.hpp"
#include "granum/study/oneway_anova.hpp"
#include "granum/study/plot_frame.hpp"
#include "granum/study/plots.hpp"
#include "granum/study/response_surface.hpp"

using namespace granum::study;

namespace {

// The elements of <g class="cls"> ... </g> (the plots do not nest groups); empty when there is no such group.
std::string svg_group_body(const std::string& svg, const std::string& cls) {
  const std::string open = "<g class=\"" + cls + "\">";
  const auto a = svg.find(open);
  if (a == std::string::npos) return {};
  const auto b = svg.find("</g>", a);
  return svg.substr(a + open.size(), b - a - open.size());
}

// Every <tag .../> or <tag ...>...</tag> in text, whole.
std::vector<std::string> svg_elements(const std::string& text, const std::string& tag) {
  std::vector<std::string> out;
  const std::string open = "<" + tag + " ";
  for (auto a = text.find(open); a != std::string::npos; a = text.find(open, a + 1)) {
    const auto close = tag == "text" ? text.find("</text>", a) + 7 : text.find("/>", a) + 2;
    out.push_back(text.substr(a, close - a));
  }
  return out;
}

// Numeric attribute name="..." of one element; NaN when absent.
double svg_number(const std::string& element, const std::string& name) {
  const auto a = element.find(" " + name + "=\"");
  if (a == std::string::npos) return std::nan("");
  return std::strtod(element.c_str() + a + name.size() + 3, nullptr);
}

std::string svg_string(const std::string& element, const std::string& name) {
  const auto a = element.find(" " + name + "=\"");
  if (a == std::string::npos) return {};
  const auto b = a + name.size() + 3;
  return element.substr(b, element.find('"', b) - b);
}

std::string svg_text_content(const std::string& element) {
  const auto a = element.find('>') + 1;
  return element.substr(a, element.rfind("</text>") - a);
}

// True when s is a whole number like "12", "-2.5" or "1e+05" (a tick label), false for a word.
bool svg_is_number(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// y = 20 + 5 A - 3 B in coded units, A and B coded over [0, 0.6]: over that box y runs from 12 to 28.
ResponseModel plot_linear_model(const std::string& response) {
  ResponseModel m;
  m.response = response;
  m.factors = {"A", "B"};
  m.coding = {FactorCoding{"A", 0.0, 0.6}, FactorCoding{"B", 0.0, 0.6}};
  m.terms = parse_model("linear", m.factors);
  m.coefficients = Eigen::Vector3d(20, 5, -3);
  m.aliased.assign(3, false);
  return m;
}

Box plot_box() { return Box{Eigen::Vector2d(0, 0), Eigen::Vector2d(0.6, 0.6)}; }

// "rgb(r,g,b)" -> r, g, b.
std::array<int, 3> svg_rgb(const std::string& s) {
  std::array<int, 3> c{};
  std::sscanf(s.c_str(), "rgb(%d,%d,%d)", &c[0], &c[1], &c[2]);
  return c;
}

}  // namespace

TEST_CASE("contour colour bar: ticks over the plotted range at their heights, response and unit", "[plots][contour]") {
  ContourOptions o;
  o.targets = {21.5};
  const std::string svg = contour_svg(plot_linear_model("aor_deg"), plot_box(), o);
  const std::string bar = svg_group_body(svg, "colour-bar");
  REQUIRE(!bar.empty());

  // The frame of the bar: the one outlined rectangle of the group.
  double top = NAN, height = NAN;
  std::vector<std::string> stripes;
  for (const auto& r : svg_elements(bar, "rect")) {
    if (svg_string(r, "fill") == "none") { top = svg_number(r, "y"); height = svg_number(r, "height"); }
    else stripes.push_back(svg_string(r, "fill"));
  }
  REQUIRE(std::isfinite(top));
  CHECK(height == Approx(400));
  // High values at the top (red end of the ramp), low at the bottom (blue end): stripes are drawn bottom first.
  REQUIRE(stripes.size() > 10);
  CHECK(svg_rgb(stripes.back())[0] > svg_rgb(stripes.back())[2]);
  CHECK(svg_rgb(stripes.front())[2] > svg_rgb(stripes.front())[0]);

  // Tick labels and tick marks, in the same order.
  std::vector<double> values, label_y;
  std::string label;
  for (const auto& t : svg_elements(bar, "text")) {
    double v = 0;
    if (svg_is_number(svg_text_content(t), v)) { values.push_back(v); label_y.push_back(svg_number(t, "y")); }
    else label = svg_text_content(t);
  }
  std::vector<double> tick_y, red_y;
  for (const auto& l : svg_elements(bar, "line"))
    (svg_string(l, "stroke") == "red" ? red_y : tick_y).push_back(svg_number(l, "y1"));
  REQUIRE(values.size() >= 4);
  REQUIRE(tick_y.size() == values.size());

  // The model's range over the box is [12, 28]: the ticks lie in it and leave less than one step at either end.
  const double step = values[1] - values[0];
  CHECK(step > 0);
  CHECK(*std::min_element(values.begin(), values.end()) >= 12 - 1e-9);
  CHECK(*std::max_element(values.begin(), values.end()) <= 28 + 1e-9);
  CHECK(*std::min_element(values.begin(), values.end()) - 12 < step);
  CHECK(28 - *std::max_element(values.begin(), values.end()) < step);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double expected = top + height * (1 - (values[i] - 12) / 16);
    CHECK(tick_y[i] == Approx(expected).margin(0.11));
    CHECK(label_y[i] == Approx(expected + 3.5).margin(0.11));  // the label centred on its tick
  }
  // The target is marked across the bar at its value.
  REQUIRE(red_y.size() == 1);
  CHECK(red_y[0] == Approx(top + height * (1 - (21.5 - 12) / 16)).margin(0.11));
  // The label names the response and its unit (from the "_deg" suffix, not repeated).
  CHECK(label == "aor (deg)");

  // An explicit unit is written after the full name.
  o.unit = "°";
  const std::string named = svg_group_body(contour_svg(plot_linear_model("AOR_90"), plot_box(), o), "colour-bar");
  CHECK(named.find(">AOR_90 (°)</text>") != std::string::npos);
  CHECK(unit_from_name("mean(rep1_deg,rep2_deg)") == "deg");
  CHECK(unit_from_name("AOR_90").empty());
}

TEST_CASE("contour reference point: a marker at its pixel position, with its label", "[plots][contour]") {
  ContourOptions o;
  o.reference = {LabelledPoint{Eigen::Vector2d(0.15, 0.36), "paper optimum"}};
  const std::string svg = contour_svg(plot_linear_model("aor_deg"), plot_box(), o);
  // The plot frame (PlotFrame defaults): x from 70 px over 480 px for A in [0, 0.6], y from 440 px up 400 px.
  CHECK(svg.find(R"(<rect x="70.0" y="40.0" width="480.0" height="400.0" fill="none" stroke="black"/>)") != std::string::npos);
  const std::string marker = svg_group_body(svg, "reference-point");
  REQUIRE(!marker.empty());
  const auto circles = svg_elements(marker, "circle");
  REQUIRE(circles.size() >= 2);
  for (const auto& c : circles) {
    CHECK(svg_number(c, "cx") == Approx(70 + 0.15 / 0.6 * 480).margin(0.06));  // 190 px
    CHECK(svg_number(c, "cy") == Approx(440 - 0.36 / 0.6 * 400).margin(0.06));  // 200 px
  }
  const auto texts = svg_elements(marker, "text");
  REQUIRE(texts.size() == 1);
  CHECK(svg_text_content(texts[0]) == "paper optimum");
  CHECK(std::abs(svg_number(texts[0], "x") - 190) < 20);  // beside the marker, not somewhere else
  CHECK(std::abs(svg_number(texts[0], "y") - 200) < 20);

  // Without a label the point is named by its factor values; a point outside the box is not drawn but listed.
  o.reference = {LabelledPoint{Eigen::Vector2d(0.45, 0.06), ""}, LabelledPoint{Eigen::Vector2d(0.9, 0.3), "far"}};
  const std::string svg2 = contour_svg(plot_linear_model("aor_deg"), plot_box(), o);
  const std::string m2 = svg_group_body(svg2, "reference-point");
  CHECK(m2.find(">A = 0.45, B = 0.06</text>") != std::string::npos);
  CHECK(svg_number(svg_elements(m2, "circle").at(0), "cx") == Approx(70 + 0.45 / 0.6 * 480).margin(0.06));
  CHECK(svg_number(svg_elements(m2, "circle").at(0), "cy") == Approx(440 - 0.06 / 0.6 * 400).margin(0.06));
  CHECK(svg2.find("far: outside the plotted range") != std::string::npos);
}

namespace {
// Value-axis ticks (value, pixel y) and the bars' rectangles of a bar chart.
struct BarChartReadBack {
  std::vector<double> tick, tick_y;
  std::string axis_label;
  std::vector<std::string> bars, categories;
};

BarChartReadBack read_bar_chart(const std::string& svg) {
  BarChartReadBack r;
  const std::string axis = svg_group_body(svg, "value-axis");
  for (const auto& t : svg_elements(axis, "text")) {
    double v = 0;
    if (svg_is_number(svg_text_content(t), v)) { r.tick.push_back(v); r.tick_y.push_back(svg_number(t, "y") - 4); }
    else r.axis_label = svg_text_content(t);
  }
  r.bars = svg_elements(svg_group_body(svg, "bars"), "rect");
  for (const auto& t : svg_elements(svg_group_body(svg, "category-labels"), "text")) r.categories.push_back(svg_text_content(t));
  return r;
}
}  // namespace

TEST_CASE("bar chart: the value axis has ticks past the largest bar, a label, and one label per bar", "[plots][bars]") {
  BarChart c;
  c.title = "AOR per material";
  c.value_label = "AOR (deg)";
  c.categories = {"Soil", "Steel", "PLA"};
  c.values = {3.2, 17.5, 9.0};
  c.errors = {0.5, 1.5, 0.0};
  const BarChartReadBack r = read_bar_chart(bar_chart_svg(c));
  REQUIRE(r.tick.size() >= 3);
  CHECK(r.axis_label == "AOR (deg)");
  CHECK(r.categories == c.categories);
  REQUIRE(r.bars.size() == 3);
  // Ticks from at or below zero to at or above the largest bar end (17.5 + 1.5), evenly spaced in pixels.
  CHECK(r.tick.front() <= 0);
  CHECK(r.tick.back() >= 19.0);
  const double px_per_unit = (r.tick_y.front() - r.tick_y.back()) / (r.tick.back() - r.tick.front());
  CHECK(px_per_unit > 0);
  for (std::size_t i = 0; i < r.tick.size(); ++i)
    CHECK(r.tick_y[i] == Approx(r.tick_y.front() - (r.tick[i] - r.tick.front()) * px_per_unit).margin(0.11));
  // The bars are drawn on that scale: from the zero tick up to their value.
  const auto zero = std::find(r.tick.begin(), r.tick.end(), 0.0);
  REQUIRE(zero != r.tick.end());
  const double y0 = r.tick_y[static_cast<std::size_t>(zero - r.tick.begin())];
  double highest_bar_top = 1e9;
  for (std::size_t i = 0; i < 3; ++i) {
    const double y = svg_number(r.bars[i], "y"), h = svg_number(r.bars[i], "height");
    CHECK(y + h == Approx(y0).margin(0.11));
    CHECK(h == Approx(c.values[i] * px_per_unit).margin(0.15));
    highest_bar_top = std::min(highest_bar_top, y);
  }
  CHECK(r.tick_y.back() <= highest_bar_top);  // the top tick is at or above the tallest bar

  // Negative values: the axis reaches below the lowest bar as well.
  c.values = {-4.2, 2.0, 7.7};
  c.errors.clear();
  const BarChartReadBack n = read_bar_chart(bar_chart_svg(c));
  REQUIRE(!n.tick.empty());
  CHECK(n.tick.front() <= -4.2);
  CHECK(n.tick.back() >= 7.7);
}

TEST_CASE("ANOVA bar charts: Pareto chart of |t| and group means with intervals", "[plots][bars]") {
  // 2^2 factorial with three centre runs: y = 10 + 3 A - 1 B (coded) plus small deviations.
  Eigen::MatrixXd x(7, 2);
  x << -1, -1, 1, -1, -1, 1, 1, 1, 0, 0, 0, 0, 0, 0;
  Eigen::VectorXd y(7);
  y << 8.1, 13.9, 5.8, 12.2, 10.1, 9.8, 10.05;
  const std::vector<std::string> f{"A", "B"};
  const ResponseSurfaceFit fit = fit_response_surface(x, y, f, {FactorCoding{"A"}, FactorCoding{"B"}}, parse_model("2fi", f));
  const std::string svg = effects_bar_svg(fit);
  const BarChartReadBack r = read_bar_chart(svg);
  REQUIRE(r.categories.size() == 3);
  CHECK(r.categories[0] == "A");  // largest |t| first
  double largest = 0;
  for (const auto& e : fit.estimates)
    if (e.term != "Intercept") largest = std::max(largest, std::abs(e.t));
  REQUIRE(!r.tick.empty());
  CHECK(r.tick.back() >= largest);
  CHECK(r.tick.front() <= 0);
  CHECK(svg_group_body(svg, "reference").find("t crit") != std::string::npos);

  const OneWayAnova a = oneway_anova({"x", "x", "x", "y", "y", "y"}, {30, 31, 32, 40, 42, 44});
  const BarChartReadBack g = read_bar_chart(group_means_svg(a, "AOR (deg)"));
  CHECK(g.categories == std::vector<std::string>{"x", "y"});
  REQUIRE(!g.tick.empty());
  CHECK(g.tick.back() >= 42 + 1);  // the mean of y plus (part of) its interval
  CHECK(g.axis_label == "AOR (deg)");
}

TEST_CASE("covering ticks reach past both ends and nice ticks stay inside", "[plots][ticks]") {
  const auto t = covering_ticks(0.0, 19.1);
  REQUIRE(t.size() >= 2);
  CHECK(t.front() <= 0.0);
  CHECK(t.back() >= 19.1);
  CHECK(t.back() - 19.1 < t[1] - t[0]);
  const auto inside = nice_ticks(12.0, 28.0, 10);
  CHECK(inside.front() >= 12.0);
  CHECK(inside.back() <= 28.0);
  const auto flat = covering_ticks(3.0, 3.0);
  REQUIRE(flat.size() >= 2);
  CHECK(flat.front() < 3.0);
  CHECK(flat.back() > 3.0);
}
