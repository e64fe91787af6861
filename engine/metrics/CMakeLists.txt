# Beats (music: onset strength + librosa 0.10 beat_track; motion: speed minima) and the evaluation metrics of §7.
ictus_engine_module(metrics TORCH
  SOURCES Beats.cpp Tempo.cpp BeatConsistency.cpp Metrics.cpp Frechet.cpp
  DEPS ictus_core)
ictus_skip_pch(Beats.cpp BeatConsistency.cpp)
