add_executable(bench_metrics MetricsBench.cpp)
target_link_libraries(bench_metrics PRIVATE ictus_metrics ictus_core benchmark::benchmark)
ictus_link_torch(bench_metrics PRIVATE)
ictus_warnings(bench_metrics)
