// Ground-truth JSON lines (groundtruth.jsonl of ldy render and ldy generate).
#include "annotations/frame_record.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ldy::fuzz::write_input(data, size, "groundtruth.jsonl");
  ldy::fuzz::expect_accept_or_named_error([&] { ldy::annotations::read_records(path); }, path);
  return 0;
}
