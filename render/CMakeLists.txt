add_library(ldy_render
  camera.cpp
  marker_pattern.cpp
  sun_sky.cpp
  ground_texture.cpp
  scene_description.cpp
  ray_scene.cpp
  renderer.cpp
  ground_truth.cpp
  image_io.cpp
)
target_include_directories(ldy_render PUBLIC ${PROJECT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(ldy_render
  PUBLIC ldy_annotations embree Eigen3::Eigen
  PRIVATE OpenImageIO::OpenImageIO TBB::tbb)
