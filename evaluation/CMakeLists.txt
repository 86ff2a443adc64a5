add_library(ldy_evaluation metrics.cpp plot.cpp report.cpp stress_report.cpp)
target_include_directories(ldy_evaluation PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ldy_evaluation SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ldy_evaluation PUBLIC ldy_annotations ldy_tracker nlohmann_json::nlohmann_json PRIVATE ${OpenCV_LIBS})
