add_executable(ldy_bench_render bench_render.cpp)
target_link_libraries(ldy_bench_render PRIVATE ldy_commands ldy_scenes ldy_render TBB::tbb benchmark::benchmark)
add_executable(ldy_bench_tracker bench_tracker.cpp)
target_link_libraries(ldy_bench_tracker PRIVATE ldy_commands ldy_training ldy_tracker benchmark::benchmark)
