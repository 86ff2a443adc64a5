# The built-in default scene is scenes/default.yaml, compiled in.
file(READ ${PROJECT_SOURCE_DIR}/scenes/default.yaml LDY_DEFAULT_SCENE_YAML)
configure_file(default_scene.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/tools/default_scene.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/default.yaml)

add_library(ldy_commands render_command.cpp dataset_command.cpp track_command.cpp eval_command.cpp
            stress_command.cpp land_command.cpp)
target_compile_definitions(ldy_commands PRIVATE LDY_VERSION="${PROJECT_VERSION}" LDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(ldy_commands PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ldy_commands PUBLIC ldy_dataset ldy_tracker ldy_landing ldy_evaluation ldy_scenes ldy_render ldy_annotations
                      PRIVATE TBB::tbb spdlog::spdlog OpenImageIO::OpenImageIO ${OpenCV_LIBS})
target_include_directories(ldy_commands SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The training commands, the only ones that link libtorch (half a second to
# load): a second program, ldy-train, that ldy hands train, anchors and
# export to. Everything else starts without libtorch.
add_library(ldy_training_commands train_command.cpp)
target_include_directories(ldy_training_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ldy_training_commands PUBLIC ldy_training)

add_executable(ldy main.cpp)
target_compile_definitions(ldy PRIVATE LDY_VERSION="${PROJECT_VERSION}")
target_link_libraries(ldy PRIVATE ldy_commands CLI11::CLI11)
add_executable(ldy-train train_main.cpp)
target_compile_definitions(ldy-train PRIVATE LDY_VERSION="${PROJECT_VERSION}")
target_link_libraries(ldy-train PRIVATE ldy_training_commands CLI11::CLI11)
add_dependencies(ldy ldy-train)  # building ldy builds the whole command
