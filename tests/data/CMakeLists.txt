# Torch-free data tests (skeleton, smoothing, dataset, sampler) and the torch batch-loader tests.
ictus_add_test(test_data SOURCES SkeletonTest.cpp SmoothingTest.cpp DatasetTest.cpp WindowSamplerTest.cpp BeatFileTest.cpp LIBS ictus_data)
ictus_add_test(test_data_loader TORCH SOURCES BatchLoaderTest.cpp LIBS ictus_loader)
