include(GoogleTest)

# Time limits, in seconds; a sanitizer build runs everything 3-10 times
# slower (docs/reliability.md, "Sanitizers"), so its limits are 3 times longer.
if(LDY_SANITIZE)
  set(LDY_TIMEOUT_SCALE 3)
else()
  set(LDY_TIMEOUT_SCALE 1)
endif()
math(EXPR LDY_TIMEOUT_TEST "600 * ${LDY_TIMEOUT_SCALE}")
math(EXPR LDY_TIMEOUT_SERIAL "1200 * ${LDY_TIMEOUT_SCALE}")
math(EXPR LDY_TIMEOUT_CLUSTER "900 * ${LDY_TIMEOUT_SCALE}")

# One test program per library, named after the folder it checks.
# ldy_test(name [SERIAL] sources...): SERIAL tests run alone.
function(ldy_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ldy_commands ldy_scenes ldy_render ldy_annotations
                        GTest::gtest_main TBB::tbb OpenImageIO::OpenImageIO)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE LDY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${LDY_TIMEOUT_SERIAL} RUN_SERIAL TRUE ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${LDY_TIMEOUT_TEST})
  endif()
endfunction()

ldy_test(test_annotations annotations/frame_record_test.cpp annotations/voc_test.cpp
         annotations/exporters_test.cpp)
# The real readers of each format run in Debian's python3 (python3-torchvision),
# not in whatever python3 comes first on PATH.
find_program(LDY_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LDY_SYSTEM_PYTHON3)
  find_program(LDY_SYSTEM_PYTHON3 python3 REQUIRED)
endif()
ldy_test(test_dataset dataset/formats_test.cpp dataset/library_test.cpp)
target_link_libraries(test_dataset PRIVATE ldy_dataset)
target_compile_definitions(test_dataset PRIVATE LDY_SYSTEM_PYTHON3="${LDY_SYSTEM_PYTHON3}")
ldy_test(test_render
  render/camera_test.cpp
  render/marker_pattern_test.cpp
  render/sun_sky_test.cpp
  render/ground_truth_test.cpp
  render/rendering_test.cpp
  render/determinism_test.cpp
  render/effects_test.cpp
  render/image_measure.cpp)
ldy_test(test_scenes scenes/scene_loader_test.cpp)
ldy_test(test_tools tools/cli_test.cpp tools/options_check_test.cpp tools/render_command_test.cpp tools/dataset_command_test.cpp
         tools/stress_command_test.cpp tools/track_command_test.cpp tools/land_command_test.cpp)
# ldy generate with an exact SIGKILL point, for the resume tests.
add_executable(generate_until_killed tools/generate_until_killed.cpp)
target_link_libraries(generate_until_killed PRIVATE ldy_dataset)
target_compile_definitions(test_tools PRIVATE LDY_BINARY="$<TARGET_FILE:ldy>"
                           LDY_GENERATE_UNTIL_KILLED="$<TARGET_FILE:generate_until_killed>")
target_link_libraries(test_tools PRIVATE ${OpenCV_LIBS})
target_include_directories(test_tools SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_tools ldy generate_until_killed)

# GCC 12 warns inside its own AVX-512 headers when Eigen's QR is inlined with -march=native.
set_source_files_properties(render/image_measure.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# libtorch's OpenMP threads spin while they wait: beside another busy test
# process on 2 cores the training test slows ten-fold. It runs alone.
ldy_test(test_training SERIAL training/onnx_export_test.cpp training/training_test.cpp)
target_link_libraries(test_training PRIVATE ldy_training nlohmann_json::nlohmann_json)
ldy_test(test_tracker tracker/profile_checker_test.cpp tracker/kalman_test.cpp tracker/inputs_test.cpp
         tracker/sequence_test.cpp tracker/fiducial_test.cpp tracker/shipped_model_test.cpp tracker/ring_proposals_test.cpp
         tracker/baseline_trackers_test.cpp tracker/marker_fit_test.cpp tracker/cost_model_test.cpp
         tracker/acquisition_test.cpp tracker/methods_test.cpp
         render/image_measure.cpp)
target_link_libraries(test_tracker PRIVATE ldy_tracker)
ldy_test(test_evaluation evaluation/metrics_test.cpp)
target_link_libraries(test_evaluation PRIVATE ldy_evaluation)
ldy_test(test_landing landing/drone_test.cpp landing/controller_test.cpp landing/landing_run_test.cpp)
target_link_libraries(test_landing PRIVATE ldy_landing nlohmann_json::nlohmann_json)

# The cluster scripts (docs/cluster.md): scripts/cluster/slurm-*.sbatch on a
# real one-node Slurm cluster that the test starts and stops, and the
# Kubernetes manifest against the API's models. Both report themselves
# skipped without what scripts/install-deps.sh --cluster installs.
add_test(NAME cluster.slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_test.sh $<TARGET_FILE:ldy> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster.slurm PROPERTIES TIMEOUT ${LDY_TIMEOUT_CLUSTER} SKIP_RETURN_CODE 77)
add_test(NAME cluster.k8s_manifest
         COMMAND ${LDY_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cluster/k8s_manifest_check.py
                 ${PROJECT_SOURCE_DIR} --self-test)
set_tests_properties(cluster.k8s_manifest PROPERTIES SKIP_RETURN_CODE 77)

# `ldy generate` killed with SIGKILL at 10 moments and resumed: each result
# equals an uninterrupted run byte for byte.
add_test(NAME tools.kill_resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/kill_resume_test.sh $<TARGET_FILE:ldy> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.kill_resume PROPERTIES TIMEOUT ${LDY_TIMEOUT_TEST})
