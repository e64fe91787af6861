cmake_minimum_required(VERSION 3.22)
project(Ictus VERSION 0.1.0 LANGUAGES C CXX)

# Ictus: music in, orchestral conductor motion out (Diffusion-Conductor on libtorch).
# Layout: engine/ (JUCE-free, libtorch) <- trainer/, exporters/, plugin/. Tests in tests/, benchmarks in bench/.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# Everything is compiled -fPIC (the plugin is a shared object), so one precompiled header serves every target.
add_compile_options(-fPIC)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ICTUS_BUILD_PLUGIN "Build the JUCE plugin (VST3 + Standalone)" ON)
option(ICTUS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ICTUS_BUILD_BENCH "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(IctusDependencies)
include(IctusSanitize)   # before the helpers: its flags must reach every target, the shared precompiled header too
include(IctusHelpers)

add_subdirectory(engine)
add_subdirectory(exporters)
add_subdirectory(synth)     # the synthetic data generator
add_subdirectory(trainer)
if(ICTUS_BUILD_PLUGIN)
  add_subdirectory(plugin)
endif()
if(ICTUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ICTUS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
