ictus_add_test(test_audio
  SOURCES MelTest.cpp DecoderTest.cpp ResamplerTest.cpp StreamingMelTest.cpp
  LIBS ictus_audio)
