ictus_add_test(test_api TORCH
  SOURCES ConductorTest.cpp BeatPhaseModelTest.cpp
  LIBS ictus_api)
