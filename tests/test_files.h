// Scratch files for tests. ctest runs tests in parallel processes, so every
// path carries the process id.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace ldy::testing {

// A path under the temporary folder, removed if it exists.
inline std::filesystem::path fresh_path(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("ldy_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p;
}

// The same, created as an empty folder.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto p = fresh_path(name);
  std::filesystem::create_directories(p);
  return p;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace ldy::testing
