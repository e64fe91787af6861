# Every dependency comes from Debian 12 packages (scripts/setup.sh installs them). Nothing is downloaded.
find_package(Torch REQUIRED)            # libtorch-dev 1.13 (CPU)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswresample libswscale)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev
find_package(CLI11 CONFIG REQUIRED)     # libcli11-dev
find_package(glm CONFIG REQUIRED)       # libglm-dev
pkg_check_modules(FLUIDSYNTH REQUIRED IMPORTED_TARGET fluidsynth)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
if(ICTUS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(ICTUS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# libtorch's CMake config adds -D_GLIBCXX_USE_CXX11_ABI and its include dirs through the imported target.
# Torch's TORCH_CXX_FLAGS is applied per target by ictus_link_torch().
