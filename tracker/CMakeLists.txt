add_library(ldy_tracker
  network_spec.cpp
  network_input.cpp
  yolo_decode.cpp
  onnx_metadata.cpp
  detector.cpp
  profile_checker.cpp
  kalman.cpp
  frame_source.cpp
  marker_tracker.cpp
  ring_proposals.cpp
  marker_fit.cpp
  cost_model.cpp
  overlay.cpp
  baseline_trackers.cpp
  fiducial_detectors.cpp
  methods.cpp
)
target_include_directories(ldy_tracker PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ldy_tracker SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ldy_tracker PUBLIC ldy_annotations ${OpenCV_LIBS} Eigen3::Eigen PRIVATE apriltag)
