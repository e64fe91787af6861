ictus_engine_module(core TORCH
  SOURCES Error.cpp Threads.cpp Npy.cpp NpyTensor.cpp AtomicFile.cpp
  DEPS Threads::Threads)
ictus_skip_pch(Error.cpp Npy.cpp AtomicFile.cpp)
