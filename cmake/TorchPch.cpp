// Carries the shared precompiled <torch/torch.h>; see IctusHelpers.cmake.
