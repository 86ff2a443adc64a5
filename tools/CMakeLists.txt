# The built-in default scene is scenes/default.yaml, compiled in.
file(READ ${PROJECT_SOURCE_DIR}/scenes/default.yaml LDY_DEFAULT_SCENE_YAML)
configure_file(default_scene.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/tools/default_scene.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/default.yaml)

add_library(ldy_commands render_command.cpp dataset_command.cpp train_command.cpp track_command.cpp
            eval_command.cpp stress_command.cpp)
target_compile_definitions(ldy_commands PRIVATE LDY_VERSION="${PROJECT_VERSION}" LDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(ldy_commands PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ldy_commands PUBLIC ldy_training ldy_tracker ldy_evaluation ldy_scenes ldy_render ldy_annotations
                      PRIVATE TBB::tbb spdlog::spdlog OpenImageIO::OpenImageIO ${OpenCV_LIBS})
target_include_directories(ldy_commands SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

add_executable(ldy main.cpp)
target_compile_definitions(ldy PRIVATE LDY_VERSION="${PROJECT_VERSION}")
target_link_libraries(ldy PRIVATE ldy_commands CLI11::CLI11)
