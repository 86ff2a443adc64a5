// The files `ldy validate --for coco|yolo` reads back from a converted
// dataset: COCO's instances JSON, or YOLO's data.yaml (the first byte picks).
#include <filesystem>

#include "dataset/reader_rules.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const bool coco = data[0] & 1;
  const std::filesystem::path dir = ldy::fuzz::scratch_dir() / (coco ? "coco" : "yolo");
  const std::string path = ldy::fuzz::write_input(
      data + 1, size - 1, coco ? "coco/annotations/instances_train.json" : "yolo/data.yaml");
  ldy::fuzz::expect_accept_or_named_error(
      [&] {
        ldy::dataset::check_for_reader(dir.string(), coco ? ldy::dataset::Reader::kCoco : ldy::dataset::Reader::kYolo);
      },
      dir.string());
  return 0;
}
