add_library(ldy_scenes scene_loader.cpp recipe.cpp)
target_include_directories(ldy_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ldy_scenes PUBLIC ldy_render PRIVATE yaml-cpp)
