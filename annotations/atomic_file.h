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

// Writes text atomically; throws std::runtime_error naming the file on failure
// (full disk, unwritable folder).
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace ldy::annotations
