# libFuzzer harnesses, one per parser (docs/reliability.md, "Fuzzing").
# Built only with -DLDY_BUILD_FUZZERS=ON and clang; scripts/fuzz.sh builds
# and runs them.
function(ldy_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

ldy_fuzzer(scene_fuzzer ldy_scenes)
ldy_fuzzer(recipe_fuzzer ldy_scenes)
ldy_fuzzer(ground_truth_fuzzer ldy_annotations)
ldy_fuzzer(predictions_fuzzer ldy_evaluation)
ldy_fuzzer(voc_fuzzer ldy_annotations)
ldy_fuzzer(reader_rules_fuzzer ldy_dataset)
ldy_fuzzer(onnx_metadata_fuzzer ldy_tracker)
ldy_fuzzer(model_fuzzer ldy_tracker)
ldy_fuzzer(image_fuzzer ldy_tracker)
ldy_fuzzer(video_fuzzer ldy_tracker)
