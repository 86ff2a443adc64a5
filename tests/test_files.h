// Scratch files for tests. ctest runs tests in parallel processes, so each
// process has its own folder, ldy_test_<pid> in the temporary folder, removed
// when the process exits normally (a crashed test leaves its files to read).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace ldy::testing {

// This process's scratch folder.
inline const std::filesystem::path& scratch_folder() {
  struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("ldy_test_" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

// A path in the scratch folder, removed if it exists.
inline std::filesystem::path fresh_path(const std::string& name) {
  const auto p = scratch_folder() / name;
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
