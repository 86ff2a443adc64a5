// A frame folder of one image: the whole-file check and the frame source of
// `ldy track --input FOLDER`. The first byte picks JPEG or PNG.
#include <filesystem>

#include "annotations/image_file.h"
#include "fuzz/fuzz_input.h"
#include "tracker/frame_source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string name = (data[0] & 1) ? "frames/000000.png" : "frames/000000.jpg";
  const std::string path = ldy::fuzz::write_input(data + 1, size - 1, name);
  const std::string folder = std::filesystem::path(path).parent_path().string();
  ldy::annotations::image_truncation(path);
  ldy::fuzz::expect_accept_or_named_error(
      [&] {
        auto source = ldy::tracker::open_frame_source(folder);
        ldy::tracker::Frame frame;
        while (source->next(frame)) {
        }
      },
      folder);
  return 0;
}
