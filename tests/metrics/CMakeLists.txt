ictus_add_test(test_metrics TORCH
  SOURCES MotionBeatsTest.cpp BeatConsistencyTest.cpp MetricsTest.cpp
  LIBS ictus_metrics ictus_core)
ictus_skip_pch(MotionBeatsTest.cpp BeatConsistencyTest.cpp)
