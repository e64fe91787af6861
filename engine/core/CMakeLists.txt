# core: torch-free basics every part uses. core_torch: the few helpers that need libtorch.
ictus_engine_module(core
  SOURCES Error.cpp Format.cpp Npy.cpp AtomicFile.cpp Threads.cpp
  DEPS Threads::Threads)
ictus_engine_module(core_torch TORCH
  SOURCES NpyTensor.cpp TorchThreads.cpp
  DEPS ictus_core)
