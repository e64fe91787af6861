# ConductorMotion100 data: skeleton and motion utilities (torch-free), dataset, window sampler, batch loader (torch).
ictus_engine_module(data TORCH
  SOURCES Skeleton.cpp Smoothing.cpp Dataset.cpp WindowSampler.cpp BatchLoader.cpp
  DEPS ictus_core Threads::Threads)
ictus_skip_pch(Skeleton.cpp Smoothing.cpp Dataset.cpp WindowSampler.cpp)
