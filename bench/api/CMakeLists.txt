# bench_generate: 60 s conducted through the public API and as `ictus generate` (a new process), phase by phase.
add_executable(bench_generate GenerateBench.cpp)
target_link_libraries(bench_generate PRIVATE ictus_api ictus_audio benchmark::benchmark)
target_compile_definitions(bench_generate PRIVATE ICTUS_BUNDLED_MODEL="${PROJECT_SOURCE_DIR}/resources/models/default.ictus"
  ICTUS_EXAMPLE_AUDIO="${PROJECT_SOURCE_DIR}/resources/example/example.ogg" ICTUS_CLI="$<TARGET_FILE:ictus>")
add_dependencies(bench_generate ictus)
ictus_warnings(bench_generate)

# bench_lookahead: Beat Consistency of streamed conducting (as the plugin feeds a session) per look-ahead, beside
# one-shot generation; the measurement behind ConductorSession::defaultLookaheadFrames.
add_executable(bench_lookahead LookaheadBench.cpp)
target_link_libraries(bench_lookahead PRIVATE ictus_api ictus_audio ictus_data ictus_beats ictus_beat_consistency ictus_exporters)
ictus_warnings(bench_lookahead)
