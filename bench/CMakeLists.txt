# Google Benchmark microbenchmarks: speed targets are measured here, never
# asserted in unit tests. docs/performance.md records the figures.
add_executable(bench_extract bench_extract.cpp)
target_link_libraries(bench_extract PRIVATE vpvisibility benchmark::benchmark embree TBB::tbb)
target_compile_definitions(bench_extract PRIVATE VPBENCH_SHARED_DATA="${VPBENCH_SHARED_DATA}")
add_executable(bench_load bench_load.cpp)
target_link_libraries(bench_load PRIVATE vpvisibility benchmark::benchmark)
add_executable(bench_solvers bench_solvers.cpp)
target_link_libraries(bench_solvers PRIVATE vpsolvers vpvisibility benchmark::benchmark)
target_compile_definitions(bench_solvers PRIVATE VPBENCH_SHARED_DATA="${VPBENCH_SHARED_DATA}"
                                                 VPBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(bench_rl bench_rl.cpp)
target_link_libraries(bench_rl PRIVATE vpsolvers vpvisibility benchmark::benchmark)
add_executable(bench_tours bench_tours.cpp)
target_link_libraries(bench_tours PRIVATE vptours vpsolvers benchmark::benchmark)
add_executable(bench_explore bench_explore.cpp)
target_link_libraries(bench_explore PRIVATE vpexplore benchmark::benchmark)
target_compile_definitions(bench_explore PRIVATE VPBENCH_SHARED_DATA="${VPBENCH_SHARED_DATA}")
