add_executable(ge_bench_sample sample_bench.cc)
target_link_libraries(ge_bench_sample PRIVATE ge::pipeline benchmark::benchmark)
target_compile_definitions(ge_bench_sample PRIVATE GE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ge_bench_sim sim_bench.cc)
target_link_libraries(ge_bench_sim PRIVATE ge::pipeline ge::planning ge::metrics ge::sim ge_bullet)
target_compile_definitions(ge_bench_sim PRIVATE GE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ge_bench_decomposition decomposition_bench.cc)
target_include_directories(ge_bench_decomposition PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
target_link_libraries(ge_bench_decomposition PRIVATE ge::sim)
target_compile_definitions(ge_bench_decomposition PRIVATE GE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
