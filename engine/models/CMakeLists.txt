# Models: encoders, M2SNet and its contrastive objective, M2S-GAN, checkpoints, the PyTorch-file reader and importer.
ictus_engine_module(models TORCH
  SOURCES MusicEncoder.cpp
  DEPS ictus_core)
