#include "render/image_io.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tbb/parallel_for.h>

#include "annotations/atomic_file.h"

namespace ldy::render {

namespace {

// sRGB encoding via a table over 4096 linear steps (exact enough for 8 bits).
struct SrgbTable {
  static constexpr int kSize = 4096;
  uint32_t value[kSize + 1];  // 32-bit entries: a table the SIMD gather can read
  SrgbTable() {
    for (int i = 0; i <= kSize; ++i) {
      const double l = double(i) / kSize;
      const double e = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
      value[i] = uint32_t(std::lround(std::clamp(e, 0.0, 1.0) * 255.0));
    }
  }
};

}  // namespace

std::vector<uint8_t> to_srgb8(const LinearImage& image) {
  std::vector<uint8_t> out;
  to_srgb8(image, out);
  return out;
}

void to_srgb8(const LinearImage& image, std::vector<uint8_t>& out) {
  static const SrgbTable table;
  out.resize(image.rgb.size());  // every byte is written below
  const size_t row = size_t(image.width) * 3;
  tbb::parallel_for(0, image.height, [&](int y) {
    // Raw pointers and no branches: the loop vectorises (a gather from the
    // table), and noisy pixels cost no mispredictions.
    const size_t n = row;  // a local: a byte store could alias a captured reference
    const float* in = image.rgb.data() + size_t(y) * n;
    uint8_t* o = out.data() + size_t(y) * n;
    const uint32_t* lut = table.value;
#pragma GCC ivdep
    for (size_t i = 0; i < n; ++i) {
      const float v = in[i];
      const float l = v > 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN and negatives to black
      o[i] = uint8_t(lut[int(l * SrgbTable::kSize + 0.5f)]);
    }
  });
}

const char* image_extension(ImageFormat format) {
  return format == ImageFormat::kJpeg ? ".jpg" : ".png";
}

void write_image_rgb8(const std::string& path, int width, int height,
                      const std::vector<uint8_t>& rgb, int jpeg_quality) {
  // Encoded in memory (OIIO's image writers do not all report a failed
  // write: libpng's is printed and ignored), then written, checked and
  // renamed into place by one function. The extension picks the writer.
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  auto out = OIIO::ImageOutput::create("frame" + ext, &memory);
  if (!out) throw std::runtime_error(path + ": no image writer for this extension");
  if (!out->supports("ioproxy")) throw std::runtime_error(path + ": the " + ext + " writer cannot encode to memory");
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("CompressionQuality", jpeg_quality);
  spec.attribute("png:compressionLevel", 1);  // fastest: frames are large and noisy
  spec.attribute("Software", "ldy");
  if (!out->open("frame" + ext, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) || !out->close())
    throw std::runtime_error(path + ": cannot encode image: " + out->geterror());
  annotations::write_bytes_atomically(path, encoded.data(), encoded.size());
}

}  // namespace ldy::render
