ictus_add_test(test_api TORCH
  SOURCES ConductorTest.cpp BeatPhaseModelTest.cpp ConductorSessionTest.cpp RequestTest.cpp
  LIBS ictus_api)
