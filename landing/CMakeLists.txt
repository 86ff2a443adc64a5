add_library(ldy_landing drone.cpp controller.cpp landing_run.cpp landing_report.cpp)
target_include_directories(ldy_landing PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ldy_landing SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ldy_landing PUBLIC ldy_render ldy_tracker ldy_evaluation ldy_annotations Eigen3::Eigen
                      nlohmann_json::nlohmann_json PRIVATE ${OpenCV_LIBS})
