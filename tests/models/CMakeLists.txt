ictus_add_test(test_models TORCH SOURCES MusicEncoderTest.cpp TorchArchiveTest.cpp LIBS ictus_models)
