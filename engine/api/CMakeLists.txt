# The front door (engine/include/ictus/Conductor.h, ConductorSession.h): the whole pipeline from audio to the motion
# as presented, torch-free in its headers, libtorch only in these .cpp files. The plugin and the CLI use it.
ictus_engine_module(api TORCH
  SOURCES Conductor.cpp RequestRules.cpp Listen.cpp ConductorSession.cpp DefaultModel.cpp
  DEPS ictus_core ictus_audio ictus_data ictus_diffusion ictus_models ${CMAKE_DL_LIBS})
target_compile_definitions(ictus_api PRIVATE ICTUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}") # the last place defaultModelPath looks
