ictus_add_test(test_models TORCH
  SOURCES MusicEncoderTest.cpp M2SNetTest.cpp TorchArchiveTest.cpp GoldenTest.cpp
  LIBS ictus_models)
