# Models: encoders, M2SNet and its contrastive objective, M2S-GAN, checkpoints, the PyTorch-file reader and importer.
ictus_engine_module(models TORCH
  SOURCES MusicEncoder.cpp MotionEncoder.cpp M2SNet.cpp M2SGan.cpp TorchArchive.cpp
  DEPS ictus_core)
