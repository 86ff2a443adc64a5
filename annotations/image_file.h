// Whether an image file is whole. Decoders accept a cut-off file: libjpeg
// fills the missing rows grey with only a warning, so a truncated frame was
// tracked and validated as if it were fine.
#pragma once

#include <optional>
#include <string>

namespace ldy::annotations {

// For .jpg / .jpeg (the end-of-image marker FF D9 in the last 32 bytes) and
// .png (the IEND chunk at the end): the reason the file is not whole, or
// nullopt when it is (or for another format, which is not checked).
std::optional<std::string> image_truncation(const std::string& path);

}  // namespace ldy::annotations
