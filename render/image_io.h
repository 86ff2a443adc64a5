// Writing rendered frames: the sRGB tone curve, 8-bit quantisation and an
// atomic OpenImageIO write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "render/scene_description.h"

namespace ldy::render {

// 8-bit sRGB, interleaved RGB, row-major; the second form reuses `out`.
std::vector<uint8_t> to_srgb8(const LinearImage& image);
void to_srgb8(const LinearImage& image, std::vector<uint8_t>& out);

// Writes an 8-bit RGB image; the format follows the file extension (.png, .jpg).
// Throws std::runtime_error naming the file; never leaves a partial file.
void write_image_rgb8(const std::string& path, int width, int height,
                      const std::vector<uint8_t>& rgb, int jpeg_quality = 95);

const char* image_extension(ImageFormat format);

}  // namespace ldy::render
