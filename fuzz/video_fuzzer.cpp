// A video file as `ldy track --input VIDEO` opens it (OpenCV VideoCapture);
// at most 8 frames are read.
#include "fuzz/fuzz_input.h"
#include "tracker/frame_source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ldy::fuzz::write_input(data, size, "input.mp4");
  ldy::fuzz::expect_accept_or_named_error(
      [&] {
        auto source = ldy::tracker::open_frame_source(path);
        ldy::tracker::Frame frame;
        for (int i = 0; i < 8 && source->next(frame); ++i) {
        }
      },
      path);
  return 0;
}
