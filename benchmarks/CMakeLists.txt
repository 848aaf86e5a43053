# Google Benchmark binaries (scripts/bench.sh builds them with
# -DRIEMBEZ_BUILD_BENCHMARKS=ON; not part of the test build).
find_package(benchmark REQUIRED)
add_executable(bench_riembez EXCLUDE_FROM_ALL bench_riembez.cpp)
target_link_libraries(bench_riembez PRIVATE riembez::riembez benchmark::benchmark)
target_compile_options(bench_riembez PRIVATE ${RIEMBEZ_WARNINGS})
add_executable(bench_memory EXCLUDE_FROM_ALL bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE riembez::riembez)
target_compile_options(bench_memory PRIVATE ${RIEMBEZ_WARNINGS})
add_executable(bench_scaling EXCLUDE_FROM_ALL bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE riembez::riembez)
target_compile_options(bench_scaling PRIVATE ${RIEMBEZ_WARNINGS})
