#pragma once
// XML text helpers shared by the VTK and SVG writers.
#include <string>
#include <string_view>

namespace granum {

// Escapes & < > " ' for use in element text and double- or single-quoted attribute values. Control characters other
// than tab/newline/CR are not allowed in XML 1.0 and are replaced by '?'.
std::string xml_escape(std::string_view text);

}  // namespace granum
