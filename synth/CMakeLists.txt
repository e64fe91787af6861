# The synthetic data generator (not part of the trainer; `ictus synth-data`, the benchmarks and the tests use it):
# procedural orchestral scores rendered with FluidSynth through rooms and mastering, and a procedural conductor.
add_library(ictus_synth STATIC
  Composer.cpp Orchestration.cpp Render.cpp RenderChain.cpp Room.cpp Mastering.cpp Codec.cpp RightHand.cpp LeftHand.cpp Body.cpp Conductor.cpp Truth.cpp SynthData.cpp)
target_include_directories(ictus_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ictus_synth PUBLIC ictus_core ictus_audio ictus_data nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::FLUIDSYNTH PkgConfig::FFMPEG Threads::Threads)
ictus_warnings(ictus_synth)
