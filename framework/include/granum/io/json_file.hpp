#pragma once
// JSON files through nlohmann_json. Parse errors are reported as "file:line:column: error: message" like CSV.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace granum::io {

// Reads and parses a JSON file. Throws std::runtime_error "file:line:column: error: ..." on bad syntax and
// "file:1:1: error: cannot open" when the file is unreadable.
nlohmann::json read_json(const std::filesystem::path& path);

// Writes `j` pretty-printed (indent 2, trailing newline) through granum::write_file_atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& j);

// Replaces NaN/inf by null: JSON has no NaN, and nlohmann would otherwise write "null" silently for some types only.
nlohmann::json finite_or_null(double v);

}  // namespace granum::io
