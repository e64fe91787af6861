# Beats (music: onset strength + librosa 0.10 beat_track; motion: speed minima) and the evaluation metrics of §7.
# Frechet.cpp calls the BLAS dsyrk_ of libblas.so.3 (OpenBLAS via Debian alternatives), which libtorch links too.
find_library(ICTUS_BLAS_LIBRARY NAMES blas libblas.so.3 REQUIRED)
ictus_engine_module(metrics TORCH
  SOURCES Beats.cpp BeatPhase.cpp BeatDecoder.cpp Tempo.cpp BeatConsistency.cpp Metrics.cpp Frechet.cpp
  DEPS ictus_core ${ICTUS_BLAS_LIBRARY})
ictus_skip_pch(Beats.cpp BeatConsistency.cpp)
