# Training is the only user of libtorch; keep it in few translation units
# (lightdenseyolo.cpp, yolo_loss.cpp, trainer.cpp), each ~30 s to compile.
add_library(ldy_training
  voc_dataset.cpp
  sampler.cpp
  curriculum.cpp
  onnx_graph.cpp
  lightdenseyolo.cpp
  yolo_loss.cpp
  trainer.cpp
)
target_include_directories(ldy_training PUBLIC ${PROJECT_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
target_compile_definitions(ldy_training PRIVATE LDY_VERSION="${PROJECT_VERSION}" ONNX_ML=1 ONNX_NAMESPACE=onnx)
target_link_libraries(ldy_training
  PUBLIC ldy_tracker ldy_annotations ${TORCH_LIBRARIES}
  PRIVATE onnx onnx_proto nlohmann_json::nlohmann_json ${OpenCV_LIBS})
# libtorch's headers trip -Wpedantic and friends; they are not ours to fix.
target_include_directories(ldy_training SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
