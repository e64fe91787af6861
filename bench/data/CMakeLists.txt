# Batch-loader throughput on a generated ~1 GB ConductorMotion100-layout folder (made in /tmp, deleted after).
add_executable(bench_data LoaderBench.cpp)
target_link_libraries(bench_data PRIVATE ictus_loader benchmark::benchmark)
ictus_link_torch(bench_data PRIVATE)
ictus_warnings(bench_data)
