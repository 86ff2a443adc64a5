add_library(ldy_annotations
  frame_record.cpp
  atomic_file.cpp
  image_file.cpp
  voc.cpp
  exporters.cpp
  seed_json.cpp
)
target_include_directories(ldy_annotations PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ldy_annotations PUBLIC nlohmann_json::nlohmann_json PRIVATE pugixml::pugixml)
