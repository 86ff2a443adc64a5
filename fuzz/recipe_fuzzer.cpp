// Dataset recipes (`ldy generate --scene RECIPE`).
#include "fuzz/fuzz_input.h"
#include "scenes/recipe.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ldy::fuzz::write_input(data, size, "recipe.yaml");
  ldy::fuzz::expect_accept_or_named_error(
      [&] {
        if (ldy::scenes::is_recipe_file(path)) ldy::scenes::load_recipe(path);
      },
      path);
  return 0;
}
