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
# Generic vs fast jets of a cubic on SO(n) (the fast path is internal to the
# library: lib/src/curves/bezier_so_n.hpp).
add_executable(bench_so_n_jets EXCLUDE_FROM_ALL bench_so_n_jets.cpp)
target_link_libraries(bench_so_n_jets PRIVATE riembez::riembez benchmark::benchmark)
target_include_directories(bench_so_n_jets PRIVATE ${CMAKE_SOURCE_DIR}/lib/src)
target_compile_options(bench_so_n_jets PRIVATE ${RIEMBEZ_WARNINGS})
