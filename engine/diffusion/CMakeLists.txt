# Diffusion: the Diffusion-Conductor denoiser, Gaussian diffusion, losses, DDIM sampling, long-form generation,
# the whole model (music encoder + denoiser) and the import of the authors' checkpoints.
ictus_engine_module(diffusion TORCH
  SOURCES Denoiser.cpp GaussianDiffusion.cpp Losses.cpp SampleDraws.cpp Sampler.cpp Framing.cpp LongForm.cpp DiffusionModel.cpp DiffusionCheckpoint.cpp FeatureCache.cpp
  DEPS ictus_core ictus_models ictus_data ictus_beats)
