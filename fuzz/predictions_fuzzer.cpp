// Prediction JSON lines, as `ldy eval --pred` reads them.
#include "evaluation/metrics.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ldy::fuzz::write_input(data, size, "predictions.jsonl");
  ldy::fuzz::expect_accept_or_named_error([&] { ldy::evaluation::read_predictions(path); }, path);
  return 0;
}
