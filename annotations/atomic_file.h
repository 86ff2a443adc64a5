// Files that appear whole or not at all: write to a temporary name in the same
// folder, flush, then rename over the destination.
#pragma once

#include <functional>
#include <string>

namespace ldy::annotations {

// Calls write(tmp_path) and renames tmp_path to path. If write throws or the
// rename fails, the temporary file is removed and the error propagates.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp_path)>& write);

// Writes bytes to a temporary name beside `path`, flushes them to the disk
// (fsync) and renames them into place; any error (a full disk, a file size
// limit) throws naming the file, and leaves neither the temporary file nor a
// partial one at `path`.
void write_bytes_atomically(const std::string& path, const void* data, size_t size);

// Copies a file the same way: read whole, then write_bytes_atomically.
void copy_file_atomically(const std::string& from, const std::string& to);

// Writes text atomically; throws std::runtime_error naming the file on failure
// (full disk, unwritable folder).
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace ldy::annotations
