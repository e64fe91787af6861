# The sanitized build: AddressSanitizer and UndefinedBehaviorSanitizer on every target, and with clang the coverage
# the libFuzzer targets of tests/fuzz need. scripts/sanitize.sh configures it (clang, build/sanitize); the normal
# build leaves it off. Libraries from Debian (libtorch, JUCE's system libraries, FFmpeg) are not instrumented: ASan
# still sees every bad access our code makes into their memory, and a crash inside them is still a crash.
option(ICTUS_SANITIZE "Build with AddressSanitizer and UBSan (and, with clang, the fuzzers of tests/fuzz)" OFF)
if(ICTUS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # Coverage counters for libFuzzer in every library; the fuzz targets alone link libFuzzer (-fsanitize=fuzzer).
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
  message(STATUS "Ictus: sanitized build (ASan + UBSan) with ${CMAKE_CXX_COMPILER_ID}")
endif()
