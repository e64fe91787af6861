ictus_add_test(test_models TORCH SOURCES MusicEncoderTest.cpp LIBS ictus_models)
