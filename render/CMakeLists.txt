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
  wind.cpp
  random.cpp
)
target_include_directories(ldy_render PUBLIC ${PROJECT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(ldy_render
  PUBLIC ldy_annotations embree Eigen3::Eigen
  PRIVATE OpenImageIO::OpenImageIO TBB::tbb)
# The per-sample lane loops are 16 wide (one Embree packet): let them use
# 512-bit vectors where the CPU has them. Nothing reads errno after maths, so
# a square root needs no branch for it, and stays in the vectorised loops.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mprefer-vector-width=512 LDY_HAS_PREFER_512)
if(LDY_NATIVE AND LDY_HAS_PREFER_512)
  set_source_files_properties(renderer.cpp ground_texture.cpp marker_pattern.cpp PROPERTIES COMPILE_OPTIONS
                              "-mprefer-vector-width=512;-fno-math-errno")
endif()
# The marker's lane path must give filtered_albedo's values exactly (a test
# checks): no fused multiply-adds in one path and not the other.
set_property(SOURCE marker_pattern.cpp APPEND PROPERTY COMPILE_OPTIONS -ffp-contract=off)
