# data: skeleton, motion utilities, dataset and window sampler (torch-free); loader: the batch loader (torch).
ictus_engine_module(data
  SOURCES Skeleton.cpp Smoothing.cpp Presentation.cpp Dataset.cpp WindowSampler.cpp BeatFile.cpp
  DEPS ictus_core nlohmann_json::nlohmann_json Threads::Threads)
ictus_engine_module(loader TORCH
  SOURCES BatchLoader.cpp
  DEPS ictus_data Threads::Threads)
