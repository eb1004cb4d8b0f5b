add_executable(ge_bench_sample sample_bench.cc)
target_link_libraries(ge_bench_sample PRIVATE ge::pipeline benchmark::benchmark)
target_compile_definitions(ge_bench_sample PRIVATE GE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ge_bench_sim sim_bench.cc)
target_link_libraries(ge_bench_sim PRIVATE ge::sim ge_bullet)
