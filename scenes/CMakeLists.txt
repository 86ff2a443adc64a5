add_library(ldy_scenes scene_loader.cpp recipe.cpp tag_grid.cpp)
target_include_directories(ldy_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ldy_scenes SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(ldy_scenes PUBLIC ldy_render PRIVATE yaml-cpp apriltag apriltag-utils ${OpenCV_LIBS})
