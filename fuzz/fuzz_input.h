// What every harness shares: a private folder per fuzzing process, the
// fuzzer's bytes written into it as a file, and the rule that a parser
// either accepts its input or throws a std::exception whose message names
// the file. Anything else (a crash, a sanitizer report, another exception,
// a message without the file) stops the fuzzer as a bug.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace ldy::fuzz {

// /dev/shm when there is one (no disk writes), else the system's temp folder.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::string pattern = (base / "ldy-fuzz.XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
      std::perror("ldy fuzz: mkdtemp");
      std::abort();
    }
    std::filesystem::path made(pattern);
    std::atexit([] { std::error_code ec; std::filesystem::remove_all(scratch_dir(), ec); });
    return made;
  }();
  return dir;
}

// Writes the input to `relative` under the scratch folder (creating its
// folders) and returns the full path.
inline std::string write_input(const uint8_t* data, size_t size, const std::string& relative) {
  const std::filesystem::path path = scratch_dir() / relative;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  out.close();
  if (!out) {
    std::perror("ldy fuzz: write");
    std::abort();
  }
  return path.string();
}

// Runs `parse`; a std::exception must name `must_name` (the file).
template <typename Parse>
void expect_accept_or_named_error(Parse&& parse, const std::string& must_name) {
  try {
    parse();
  } catch (const std::exception& e) {
    const std::string what = e.what();
    if (what.find(must_name) == std::string::npos) {
      std::fprintf(stderr, "ldy fuzz: the error does not name %s: %s\n", must_name.c_str(), what.c_str());
      std::abort();
    }
  }
}

}  // namespace ldy::fuzz
