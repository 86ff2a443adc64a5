add_library(ldy_dataset
  voc_dataset.cpp
  convert.cpp
  reader_rules.cpp
)
target_include_directories(ldy_dataset PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ldy_dataset PUBLIC ldy_annotations PRIVATE OpenImageIO::OpenImageIO yaml-cpp)
