# Datasets: planning, rendering, finalising, merging and validating ldy's own
# (docs/datasets.md), and reading, converting and checking any VOC folder.
add_library(ldy_dataset
  plan.cpp
  sequence_renderer.cpp
  layout.cpp
  generate.cpp
  merge.cpp
  validate.cpp
  voc_dataset.cpp
  convert.cpp
  reader_rules.cpp
)
target_compile_definitions(ldy_dataset PRIVATE LDY_VERSION="${PROJECT_VERSION}")
target_include_directories(ldy_dataset PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ldy_dataset PUBLIC ldy_scenes ldy_render ldy_annotations
                      PRIVATE OpenImageIO::OpenImageIO yaml-cpp TBB::tbb)
