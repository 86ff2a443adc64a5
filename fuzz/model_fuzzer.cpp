// The model loader of `ldy track --model`: the metadata check, the network
// description, then OpenCV DNN's ONNX importer.
#include "fuzz/fuzz_input.h"
#include "tracker/detector.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ldy::fuzz::write_input(data, size, "model.onnx");
  ldy::fuzz::expect_accept_or_named_error([&] { ldy::tracker::Detector detector(path); }, path);
  return 0;
}
