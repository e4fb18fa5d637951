# Benchmarks (Google Benchmark). Run: scripts/bench, which writes JSON to build/bench/*.json.
add_executable(bench_physics_step bench_physics_step.cc)
target_link_libraries(bench_physics_step PRIVATE bunnysim_scene benchmark::benchmark)
target_compile_definitions(bench_physics_step PRIVATE BUNNYSIM_SOURCE_DIR="${BUNNYSIM_SOURCE_DIR}")
bunnysim_target_defaults(bench_physics_step)

add_executable(bench_render bench_render.cc)
target_link_libraries(bench_render PRIVATE bunnysim_render benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE BUNNYSIM_SOURCE_DIR="${BUNNYSIM_SOURCE_DIR}")
bunnysim_target_defaults(bench_render)

add_executable(bench_cameras bench_cameras.cc)
target_link_libraries(bench_cameras PRIVATE bunnysim_scene benchmark::benchmark)
target_compile_definitions(bench_cameras PRIVATE BUNNYSIM_SOURCE_DIR="${BUNNYSIM_SOURCE_DIR}")
bunnysim_target_defaults(bench_cameras)

add_executable(bench_fpga bench_fpga.cc)
target_link_libraries(bench_fpga PRIVATE bunnysim_scene benchmark::benchmark)
target_compile_definitions(bench_fpga PRIVATE BUNNYSIM_SOURCE_DIR="${BUNNYSIM_SOURCE_DIR}")
bunnysim_target_defaults(bench_fpga)
