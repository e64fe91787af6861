ictus_add_test(test_metrics TORCH
  SOURCES BeatsTest.cpp BeatsFixtureTest.cpp BeatConsistencyTest.cpp BeatPhaseTest.cpp BeatDecoderTest.cpp MetricsTest.cpp
  LIBS ictus_metrics ictus_core)
ictus_skip_pch(BeatsTest.cpp BeatsFixtureTest.cpp BeatConsistencyTest.cpp)

# End to end through the audio engineer's mel, when that module is part of the build.
if(TARGET ictus_audio)
  ictus_add_test(test_metrics_audio SOURCES BeatsAudioTest.cpp LIBS ictus_metrics ictus_audio ictus_core)
endif()
