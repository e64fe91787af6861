ictus_add_test(test_diffusion TORCH
  SOURCES DenoiserTest.cpp ScheduleTest.cpp LossTest.cpp SamplerTest.cpp FramingTest.cpp FeatureCacheTest.cpp
  LIBS ictus_diffusion_training)
ictus_add_test(test_diffusion_golden TORCH
  SOURCES GoldenTest.cpp
  LIBS ictus_diffusion)
ictus_add_test(test_diffusion_training TORCH
  SOURCES OverfitTest.cpp LongFormTest.cpp DistillationTest.cpp
  LIBS ictus_diffusion_training)
