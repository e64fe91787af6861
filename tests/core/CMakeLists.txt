ictus_add_test(test_core TORCH SOURCES NpyTest.cpp AtomicFileTest.cpp LIBS ictus_core)
ictus_skip_pch(AtomicFileTest.cpp)
