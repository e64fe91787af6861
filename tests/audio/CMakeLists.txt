pkg_check_modules(ICTUS_SOXR REQUIRED IMPORTED_TARGET soxr) # libsoxr-dev, pulled in by libswresample-dev
ictus_add_test(test_audio
  SOURCES MelTest.cpp DecoderTest.cpp ResamplerTest.cpp StreamingMelTest.cpp
  LIBS ictus_audio PkgConfig::ICTUS_SOXR)
