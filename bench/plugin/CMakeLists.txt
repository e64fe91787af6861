# bench_plugin: processBlock cost (512-sample stereo), editor paint time, capture-to-motion latency.
if(NOT TARGET ictus_plugin)
  return()
endif()
add_executable(bench_plugin PluginBench.cpp)
target_link_libraries(bench_plugin PRIVATE ictus_plugin benchmark::benchmark)
target_include_directories(bench_plugin PRIVATE $<TARGET_PROPERTY:ictus_plugin,INCLUDE_DIRECTORIES>)
target_compile_definitions(bench_plugin PRIVATE ICTUS_BUNDLED_MODEL="${PROJECT_SOURCE_DIR}/resources/models/default.ictus")
ictus_warnings(bench_plugin)
