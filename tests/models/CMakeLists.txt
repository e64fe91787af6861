ictus_add_test(test_models TORCH
  SOURCES ContrastiveTest.cpp ConfigJsonTest.cpp MusicEncoderTest.cpp BeatNetTest.cpp M2SNetTest.cpp M2SGanTest.cpp CheckpointTest.cpp ImporterTest.cpp
          TorchArchiveTest.cpp GoldenTest.cpp
  LIBS ictus_models ictus_metrics)
