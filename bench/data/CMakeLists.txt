# Batch-loader throughput on a generated ~1 GB ConductorMotion100-layout folder (made in /tmp, deleted after).
add_executable(bench_data LoaderBench.cpp)
target_link_libraries(bench_data PRIVATE ictus_loader benchmark::benchmark)
ictus_link_torch(bench_data PRIVATE)
ictus_warnings(bench_data)

# presentMotion on 1, 10 and 60 minutes of motion (what the plugin's ShownMotion pays per extension).
add_executable(bench_presentation PresentationBench.cpp)
target_link_libraries(bench_presentation PRIVATE ictus_data benchmark::benchmark)
ictus_warnings(bench_presentation)
