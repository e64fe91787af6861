# Synthetic ConductorMotion-format data: procedural orchestral scores rendered with FluidSynth, a procedural conductor.
add_library(ictus_synth STATIC
  Composer.cpp Orchestration.cpp Render.cpp RenderChain.cpp Room.cpp Mastering.cpp Codec.cpp RightHand.cpp LeftHand.cpp Body.cpp Conductor.cpp Truth.cpp SynthData.cpp)
target_include_directories(ictus_synth PUBLIC ${PROJECT_SOURCE_DIR}/trainer ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(ictus_synth PUBLIC ictus_core ictus_audio ictus_data nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::FLUIDSYNTH PkgConfig::FFMPEG Threads::Threads)
ictus_warnings(ictus_synth)
