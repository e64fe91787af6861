# The evaluation metrics of §7: MSE, FGD, Beat Consistency and Diversity (the music's beats come from engine/beats).
# Frechet.cpp calls the BLAS dsyrk_ of libblas.so.3 (OpenBLAS via Debian alternatives), which libtorch links too.
find_library(ICTUS_BLAS_LIBRARY NAMES blas libblas.so.3 REQUIRED)
# beat_consistency: the torch-free part (motion beats, BC), which the VST3 host test links to check a plugin's beats.
ictus_engine_module(beat_consistency SOURCES MotionBeats.cpp BeatConsistency.cpp DEPS ictus_core)
ictus_engine_module(metrics TORCH
  SOURCES Metrics.cpp Frechet.cpp
  DEPS ictus_core ictus_beats ictus_beat_consistency ${ICTUS_BLAS_LIBRARY})
