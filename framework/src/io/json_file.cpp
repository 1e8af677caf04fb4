// JSON reading/writing with compiler-style error positions (nlohmann reports a byte offset; we convert it).
#include "granum/io/json_file.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/core/atomic_file.hpp"

namespace granum::io {

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}:1:1: error: cannot open file", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based and points just past the offending character.
    std::size_t byte = e.byte == 0 ? 0 : e.byte - 1;
    if (byte > text.size()) byte = text.size();
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i < byte; ++i) {
      if (text[i] == '\n') { ++line; col = 1; } else { ++col; }
    }
    std::string msg = e.what();
    // Drop nlohmann's own "[json.exception.parse_error.101] parse error at line 1, column 2: " prefix.
    // (the position is given in our own form; the rest says what was wrong, e.g. "syntax error while parsing value -
    // invalid literal; last read: 'A'")
    if (msg.rfind("[json.exception", 0) == 0) {
      const auto at = msg.find("column ");
      const auto p = msg.find(": ", at == std::string::npos ? 0 : at);
      if (p != std::string::npos) msg = msg.substr(p + 2);
    }
    throw std::runtime_error(fmt::format("{}:{}:{}: error: not valid JSON: {}", path.string(), line, col, msg));
  }
}

void write_json(const std::filesystem::path& path, const nlohmann::json& j) {
  granum::write_file_atomically(path, j.dump(2) + "\n");
}

nlohmann::json finite_or_null(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;
}

}  // namespace granum::io
