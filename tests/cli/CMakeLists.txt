# End-to-end tests of the `ictus` command on small datasets made in the tests.
ictus_add_test(test_cli SOURCES CliTest.cpp RenderCommandTest.cpp CliTestSupport.cpp LIBS ictus_models ictus_metrics ictus_data nlohmann_json::nlohmann_json)
ictus_link_torch(test_cli PRIVATE)
target_compile_definitions(test_cli PRIVATE ICTUS_EXECUTABLE="$<TARGET_FILE:ictus>")
add_dependencies(test_cli ictus)

# What every command shares: progress lines, option checks, FFmpeg's messages (no torch: the CLI's support library).
ictus_add_test(test_cli_support SOURCES ProgressTest.cpp FfmpegLogTest.cpp LIBS ictus_cli_support PkgConfig::FFMPEG)

# The report pages in headless Chromium (skipped where it is not installed): they play, draw and log no script error.
ictus_add_test(test_report_page SOURCES ReportPageTest.cpp CliTestSupport.cpp LIBS ictus_painter ictus_core)
target_compile_definitions(test_report_page PRIVATE ICTUS_EXECUTABLE="$<TARGET_FILE:ictus>")
add_dependencies(test_report_page ictus)

# Data-parallel training: the c10d world and gradient averaging in threads, then jobs of processes on loopback.
ictus_add_test(test_world SOURCES WorldTest.cpp LIBS ictus_distributed)
ictus_add_test(test_distributed SOURCES DistributedTest.cpp CliTestSupport.cpp LIBS ictus_distributed ictus_models nlohmann_json::nlohmann_json)
ictus_link_torch(test_distributed PRIVATE)
target_compile_definitions(test_distributed PRIVATE ICTUS_EXECUTABLE="$<TARGET_FILE:ictus>")
add_dependencies(test_distributed ictus)
