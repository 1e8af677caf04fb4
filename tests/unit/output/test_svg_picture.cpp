// Drum cross-section SVG: well-formed, one circle per particle, the profile, the fit and the AOR text.
#include <catch2/catch.hpp>

#include <cmath>

#include "granum/output/svg_picture.hpp"
#include "xml_check.hpp"

using namespace granum;
using granum::test::parse_xml;
using granum::test::XmlNode;

TEST_CASE("drum section SVG", "[svg]") {
  DrumSection s;
  for (int i = 0; i < 17; ++i) s.particles.push_back({-0.05 + 0.006 * i, -0.02 + 0.002 * i, 1.5e-3});
  for (int i = 0; i < 9; ++i) s.profile.push_back({-0.04 + 0.01 * i, 0.7 * (-0.04 + 0.01 * i), i > 1 && i < 7, i > 1 && i < 7 ? "" : "trimmed"});
  s.has_fit = true;
  s.slope = std::tan(35.0 / kDegPerRad);
  s.fit_x_min = -0.02;
  s.fit_x_max = 0.02;
  s.angle_deg = 35.0;
  s.r_squared = 0.987;
  DrumPictureOptions opt;
  opt.drum_radius = 0.075;
  opt.title = "steel <45 deg> & acrylic cover";
  const XmlNode root = parse_xml(drum_section_svg(s, opt));
  CHECK(root.name == "svg");
  std::size_t particles = 0, drum = 0, used = 0, dropped = 0;
  for (const XmlNode* c : root.find_all("circle")) {
    const std::string cls = c->attrs.at("class");
    particles += cls == "particle";
    drum += cls == "drum";
    used += cls == "profile-used";
    dropped += cls == "profile-dropped";
  }
  CHECK(particles == 17);
  CHECK(drum == 1);
  CHECK(used == 5);
  CHECK(dropped == 4);
  CHECK(root.find_all("line").size() == 1);
  bool aor_text = false, title = false;
  for (const XmlNode* t : root.find_all("text")) {
    if (t->attrs.at("class") == "aor") aor_text = t->text.find("AOR = 35.00") != std::string::npos;
    if (t->attrs.at("class") == "title") title = t->text == opt.title;
  }
  CHECK(aor_text);
  CHECK(title);
  // The fitted line rises to the right on screen (SVG y down) for a positive slope.
  const auto line = root.find_all("line").at(0);
  CHECK(std::stod(line->attrs.at("y2")) < std::stod(line->attrs.at("y1")));
  // Without a fit: no line, the message instead.
  DrumSection none;
  none.message = "fewer than 3 particles in the slab";
  const XmlNode r2 = parse_xml(drum_section_svg(none));
  CHECK(r2.find_all("line").empty());
  CHECK(r2.find_all("text").at(0)->text.find("fewer than 3") != std::string::npos);
}
