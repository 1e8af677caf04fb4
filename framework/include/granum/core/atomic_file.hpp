#pragma once
// Crash-safe file output: write to a temporary file in the same folder, fsync, then rename over the target.
// An interrupted write leaves either the previous complete file or the new one, never a truncated file.
#include <filesystem>
#include <string_view>

namespace granum {

// Writes `content` to `path` atomically. Throws std::runtime_error (with the path and errno text) on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);
// The same, creating the file's folder first (an output path the user named: reports, plots, JSON).
void write_output_file(const std::filesystem::path& path, std::string_view content);

}  // namespace granum
