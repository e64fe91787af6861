ictus_add_test(test_api TORCH
  SOURCES ConductorTest.cpp
  LIBS ictus_api)
