ictus_add_test(test_beats TORCH
  SOURCES BeatsTest.cpp BeatsFixtureTest.cpp BeatPhaseTest.cpp BeatDecoderTest.cpp
  LIBS ictus_beats ictus_core)
ictus_skip_pch(BeatsTest.cpp BeatsFixtureTest.cpp)

# End to end through the audio engineer's mel, when that module is part of the build.
if(TARGET ictus_audio)
  ictus_add_test(test_beats_audio SOURCES BeatsAudioTest.cpp LIBS ictus_beats ictus_audio ictus_core)
endif()
