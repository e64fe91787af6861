# Throughput of the synthetic data generator (one 60-s folder and its stages) and the generator's report/pictures.
add_executable(bench_synth SynthBench.cpp)
target_link_libraries(bench_synth PRIVATE ictus_synth benchmark::benchmark)
ictus_warnings(bench_synth)

add_executable(synth_report SynthReport.cpp SynthPictures.cpp)
target_link_libraries(synth_report PRIVATE ictus_synth ictus_metrics ictus_data PkgConfig::CAIRO)
ictus_warnings(synth_report)
