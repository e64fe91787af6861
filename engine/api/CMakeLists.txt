# The torch-free facade (api/Conductor.h) that the plugin and the CLI use; libtorch only in the .cpp files.
find_package(OpenSSL REQUIRED)  # libssl-dev: SHA-256 of checkpoint files (the model hash)
ictus_engine_module(api TORCH
  SOURCES Conductor.cpp
  DEPS ictus_core ictus_diffusion ictus_models OpenSSL::Crypto)
