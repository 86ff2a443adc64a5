#include "annotations/image_file.h"

#include <algorithm>
#include <cctype>
#include <fstream>

namespace ldy::annotations {

std::optional<std::string> image_truncation(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  const bool jpeg = ext == ".jpg" || ext == ".jpeg", png = ext == ".png";
  if (!jpeg && !png) return std::nullopt;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "cannot be opened";
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 32);
  std::string end(static_cast<size_t>(tail), '\0');
  in.seekg(size - tail);
  in.read(end.data(), tail);
  if (!in) return "cannot be read";
  if (jpeg) {
    // Writers may pad after the marker; it must be there, near the end.
    for (size_t i = 0; i + 1 < end.size(); ++i)
      if (static_cast<unsigned char>(end[i]) == 0xFF && static_cast<unsigned char>(end[i + 1]) == 0xD9) return std::nullopt;
    return "is truncated: no JPEG end-of-image marker (" + std::to_string(size) + " bytes)";
  }
  // The IEND chunk: length 0, "IEND", CRC AE 42 60 82.
  if (end.size() >= 12 && end.compare(end.size() - 8, 4, "IEND") == 0) return std::nullopt;
  return "is truncated: no PNG IEND chunk (" + std::to_string(size) + " bytes)";
}

}  // namespace ldy::annotations
