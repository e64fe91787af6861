# core: torch-free basics every part uses (OpenSSL for SHA-256). core_torch: the few helpers that need libtorch.
find_package(OpenSSL REQUIRED) # libssl-dev
ictus_engine_module(core
  SOURCES Error.cpp Format.cpp Npy.cpp AtomicFile.cpp Threads.cpp Sha256.cpp
  DEPS Threads::Threads OpenSSL::Crypto)
ictus_engine_module(core_torch TORCH
  SOURCES NpyTensor.cpp TorchThreads.cpp
  DEPS ictus_core)
