# Models: encoders, M2SNet and its contrastive objective, M2S-GAN, checkpoints, the PyTorch-file reader and importer.
ictus_engine_module(models TORCH
  SOURCES SyncableBatchNorm.cpp MusicEncoder.cpp BeatNet.cpp MotionEncoder.cpp M2SNet.cpp Contrastive.cpp M2SGan.cpp TorchArchive.cpp Pickle.cpp StateDict.cpp Checkpoint.cpp Importer.cpp
  DEPS ictus_core nlohmann_json::nlohmann_json)
