#include "annotations/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <unistd.h>

namespace ldy::annotations {

namespace fs = std::filesystem;

void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp_path)>& write) {
  const fs::path target(path);
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
  try {
    write(tmp.string());
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string reason = ec.message();  // before remove() overwrites ec
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot rename temporary file into place: " + reason);
  }
}

void write_bytes_atomically(const std::string& path, const void* data, size_t size) {
  write_atomically(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
    errno = 0;
    const size_t written = std::fwrite(data, 1, size, f);
    int saved_errno = errno;
    const bool flushed = std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
    if (saved_errno == 0) saved_errno = errno;
    const bool closed = std::fclose(f) == 0;
    if (saved_errno == 0) saved_errno = errno;
    if (written != size || !flushed || !closed)
      throw std::runtime_error(path + ": write failed after " + std::to_string(written) + " of " +
                               std::to_string(size) + " bytes: " +
                               (saved_errno ? std::strerror(saved_errno) : "unknown error"));
  });
}

void copy_file_atomically(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw std::runtime_error(from + ": cannot open for reading: " + std::strerror(errno));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(from + ": read failed");
  write_bytes_atomically(to, bytes.data(), bytes.size());
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_bytes_atomically(path, text.data(), text.size());
}

}  // namespace ldy::annotations
