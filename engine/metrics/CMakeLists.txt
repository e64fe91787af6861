# Beats (music: onset strength + librosa 0.10 beat_track; motion: speed minima) and the evaluation metrics of §7.
# Frechet.cpp calls the BLAS dsyrk_ of libblas.so.3 (OpenBLAS via Debian alternatives), which libtorch links too.
find_library(ICTUS_BLAS_LIBRARY NAMES blas libblas.so.3 REQUIRED)
# beat_consistency: the torch-free part (motion beats, BC), which the VST3 host test links to check a plugin's beats.
ictus_engine_module(beat_consistency SOURCES MotionBeats.cpp BeatConsistency.cpp DEPS ictus_core)
ictus_engine_module(metrics TORCH
  SOURCES Beats.cpp BeatPhase.cpp BeatDecoder.cpp Tempo.cpp Metrics.cpp Frechet.cpp
  DEPS ictus_core ictus_beat_consistency ${ICTUS_BLAS_LIBRARY})
ictus_skip_pch(Beats.cpp)
