#pragma once
// Shared by the in-process `granum study` CLI tests: a per-process temporary folder and a std::cout/std::cerr capture.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

namespace granum::test {

// Per process: ctest runs the test cases of one executable in parallel, each in its own process.
inline std::filesystem::path cli_temp_dir(const std::string& prefix) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// Captures std::cout and std::cerr while alive, so the tests can check the messages (and stay quiet).
struct Capture {
  std::ostringstream out, err;
  std::streambuf* old_out = std::cout.rdbuf(out.rdbuf());
  std::streambuf* old_err = std::cerr.rdbuf(err.rdbuf());
  Capture() = default;
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  ~Capture() {
    std::cout.rdbuf(old_out);
    std::cerr.rdbuf(old_err);
  }
};

}  // namespace granum::test
