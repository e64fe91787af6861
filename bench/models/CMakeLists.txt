add_executable(bench_models ModelsBench.cpp)
target_link_libraries(bench_models PRIVATE ictus_models benchmark::benchmark)
ictus_link_torch(bench_models PRIVATE)
ictus_warnings(bench_models)
