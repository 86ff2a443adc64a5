// Scene YAML (with distributions), parsed as `ldy render --scene` does.
#include <string>

#include "fuzz/fuzz_input.h"
#include "scenes/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  ldy::fuzz::expect_accept_or_named_error([&] { ldy::scenes::load_scene_text(yaml, "fuzz-scene.yaml"); },
                                          "fuzz-scene.yaml");
  return 0;
}
