# Beats: the music's beats that generation follows and the evaluation scores against: onset strength and librosa
# 0.10's tracker (Beats), the tempogram (Tempo), the beat network's Viterbi decoder (BeatDecoder) and the beat and
# bar phase of the condition (BeatPhase). engine/beats/README.md has the rules.
ictus_engine_module(beats TORCH
  SOURCES Beats.cpp BeatPhase.cpp BeatDecoder.cpp Tempo.cpp
  DEPS ictus_core)
ictus_skip_pch(Beats.cpp)
