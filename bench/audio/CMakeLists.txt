add_executable(bench_audio AudioBench.cpp)
target_link_libraries(bench_audio PRIVATE ictus_audio ictus_core_torch benchmark::benchmark)
ictus_warnings(bench_audio)
