// The one SVG writer: attribute values and text are escaped, groups nest, the document is well-formed XML that a
// strict reader takes back with the values it was given.
#include <catch2/catch.hpp>

#include "../output/xml_check.hpp"
#include "granum/io/svg_document.hpp"

using granum::SvgDocument;
using granum::test::parse_xml;
using granum::test::XmlNode;

TEST_CASE("SVG writer escapes what it is given and nests its groups", "[svg]") {
  SvgDocument doc(320, 200);
  doc.begin_group({{"class", "legend"}, {"data-note", "a \"quoted\" <note> & 'more'"}});
  doc.element("circle", {{"class", "mark"}, {"cx", "10.50"}, {"cy", "20.25"}, {"r", "3"}});
  doc.element("text", {{"class", "label"}, {"x", "1"}, {"y", "2"}}, "AOR < 45\u00b0 & rising");
  doc.end_group();
  doc.text(5, 6, "x & y");
  const XmlNode root = parse_xml(doc.str());
  CHECK(root.name == "svg");
  CHECK(root.attrs.at("width") == "320");
  CHECK(root.attrs.at("height") == "200");
  const auto groups = root.find_all("g");
  REQUIRE(groups.size() == 1);
  CHECK(groups[0]->attrs.at("data-note") == "a \"quoted\" <note> & 'more'");
  const auto circles = groups[0]->find_all("circle");
  REQUIRE(circles.size() == 1);
  CHECK(circles[0]->attrs.at("cx") == "10.50");
  const auto texts = root.find_all("text");
  REQUIRE(texts.size() == 2);
  CHECK(texts[0]->attrs.at("class") == "label");
  CHECK(texts[0]->text == "AOR < 45\u00b0 & rising");
  CHECK(texts[1]->text == "x & y");
}
