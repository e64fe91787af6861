# Diffusion: the Diffusion-Conductor denoiser, Gaussian diffusion, DDIM sampling, long-form generation, the whole
# model (music encoder + denoiser) and the import of the authors' checkpoints: what inference needs.
ictus_engine_module(diffusion TORCH
  SOURCES Denoiser.cpp GaussianDiffusion.cpp Sampler.cpp Framing.cpp LongForm.cpp DiffusionModel.cpp DiffusionCheckpoint.cpp
  DEPS ictus_core ictus_models ictus_data ictus_beats)
# diffusion_training: the losses, the per-sample draws, the training step and the music-feature cache, which only
# the trainer (and its tests and benchmarks) link.
ictus_engine_module(diffusion_training TORCH
  SOURCES Losses.cpp SampleDraws.cpp DiffusionTraining.cpp FeatureCache.cpp Distillation.cpp
  DEPS ictus_diffusion ictus_data)
