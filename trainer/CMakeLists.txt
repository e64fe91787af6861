# The `ictus` command: thin subcommands over the engine and exporters.
# What the subcommands share (progress, logs, signals): a library so the CLI tests can link it too.
add_library(ictus_cli_support STATIC support/Progress.cpp support/Interrupt.cpp support/JsonLog.cpp support/Checks.cpp support/FfmpegLog.cpp)
target_include_directories(ictus_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ictus_cli_support PUBLIC ictus_core nlohmann_json::nlohmann_json CLI11::CLI11 PRIVATE PkgConfig::FFMPEG)
ictus_warnings(ictus_cli_support)

# Data parallelism on PyTorch's c10d (TCPStore rendezvous, ProcessGroupGloo): libtorch carries it, Gloo's headers
# come from libgloo-dev. Its own library so that the tests can run a world of threads.
find_package(Gloo REQUIRED CONFIG)
add_library(ictus_distributed STATIC distributed/World.cpp distributed/GradientSync.cpp distributed/Launcher.cpp distributed/SyncBatchNorm.cpp)
target_include_directories(ictus_distributed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(ictus_distributed PRIVATE USE_C10D_GLOO USE_DISTRIBUTED)
target_link_libraries(ictus_distributed PUBLIC ictus_core ictus_models ${TORCH_LIBRARIES} PRIVATE gloo nlohmann_json::nlohmann_json) # no shared PCH: its macros differ
ictus_warnings(ictus_distributed)

# commands/: one file per subcommand (parse -> call -> print); training/: the loop, state and options the training
# commands share; report/: the evaluation and the HTML pages and reports generate and evaluate write.
file(GLOB ictus_command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/training/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_executable(ictus main.cpp ${ictus_command_sources})
set_source_files_properties(commands/GenerateCommand.cpp PROPERTIES COMPILE_DEFINITIONS "ICTUS_VERSION=\"${PROJECT_VERSION}\"")
target_link_libraries(ictus PRIVATE ictus_cli_support ictus_distributed ictus_engine CLI11::CLI11)
ictus_link_torch(ictus PRIVATE)
foreach(lib ictus_synth ictus_exporters)
  if(TARGET ${lib})
    target_link_libraries(ictus PRIVATE ${lib})
  endif()
endforeach()
ictus_warnings(ictus)
