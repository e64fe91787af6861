# Audio: decoding (FFmpeg), resampling (libswresample + soxr), the §2 mel spectrogram, streaming mel. Torch-free.
ictus_engine_module(audio
  SOURCES AudioDecoder.cpp Resampler.cpp MelKernel.cpp MelSpectrogram.cpp StreamingMel.cpp
  DEPS ictus_core PkgConfig::FFMPEG)
