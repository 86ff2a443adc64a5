// Pascal VOC annotation XML.
#include "annotations/voc.h"
#include "fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ldy::fuzz::write_input(data, size, "Annotations/seq0000_00000.xml");
  ldy::fuzz::expect_accept_or_named_error([&] { ldy::annotations::read_voc(path); }, path);
  return 0;
}
