# libFuzzer targets, one per reader of outside bytes (README: "Fuzzing and sanitizers"). Each is built only in the
# sanitized clang build (scripts/sanitize.sh, build/sanitize); the normal build's ctest builds that tree first
# (fuzz.build) and then runs every fuzzer from its committed corpus for ICTUS_FUZZ_SECONDS seconds. Without clang
# the fuzz tests are skipped with a message. scripts/fuzz.sh runs them longer.
set(ICTUS_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzzer runs in ctest")
set(ICTUS_FUZZ_SEED 1 CACHE STRING "libFuzzer seed of the ctest runs (the same inputs every run)")
option(ICTUS_FUZZ_IN_CTEST "Build and run the fuzzers in ctest when clang++ is found" ON)

# name -> source; the plugin's two need the plugin library.
set(ictus_fuzzers npy beat_file checkpoint model_config torch_archive importer audio plugin_state capture_cache)
set(ictus_fuzz_npy_source NpyFuzzer.cpp)
set(ictus_fuzz_beat_file_source BeatFileFuzzer.cpp)
set(ictus_fuzz_checkpoint_source CheckpointFuzzer.cpp)
set(ictus_fuzz_model_config_source ModelConfigFuzzer.cpp)
set(ictus_fuzz_torch_archive_source TorchArchiveFuzzer.cpp)
set(ictus_fuzz_importer_source ImporterFuzzer.cpp)
set(ictus_fuzz_audio_source AudioFuzzer.cpp)
set(ictus_fuzz_plugin_state_source PluginStateFuzzer.cpp)
set(ictus_fuzz_capture_cache_source CaptureCacheFuzzer.cpp)
set(ictus_fuzz_npy_libs ictus_core)
set(ictus_fuzz_beat_file_libs ictus_data)
set(ictus_fuzz_checkpoint_libs ictus_api ictus_models)
set(ictus_fuzz_model_config_libs ictus_diffusion ictus_models)
set(ictus_fuzz_torch_archive_libs ictus_models)
set(ictus_fuzz_importer_libs ictus_models)
set(ictus_fuzz_audio_libs ictus_audio)
set(ictus_fuzz_plugin_state_libs ictus_plugin)
set(ictus_fuzz_capture_cache_libs ictus_plugin)
set(ictus_fuzz_torch checkpoint model_config torch_archive importer)

find_program(ICTUS_XVFB_RUN_FUZZ xvfb-run)
set(ictus_fuzz_runner ${CMAKE_CURRENT_SOURCE_DIR}/run-fuzzer.sh)

# One ctest test running a built fuzzer from its corpus (a copy: the committed corpus is never written to).
function(ictus_fuzz_test name binary)
  # A fixed seed: a ctest run repeats the mutations of the last one as far as its time allows, so that CI does not
  # turn red on a new input found by chance (a CI run once found one in 20 s); scripts/fuzz.sh's long runs draw new
  # seeds and find them.
  set(prefix env ICTUS_FUZZ_SEED=${ICTUS_FUZZ_SEED})
  if(name STREQUAL "plugin_state" AND ICTUS_XVFB_RUN_FUZZ)
    list(APPEND prefix "ICTUS_FUZZ_WRAPPER=${ICTUS_XVFB_RUN_FUZZ} -a")
  endif()
  add_test(NAME fuzz.${name}
           COMMAND ${prefix} ${ictus_fuzz_runner} ${binary} ${CMAKE_CURRENT_SOURCE_DIR} ${name} ${ICTUS_FUZZ_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz-runs)
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600 ${ARGN})
endfunction()

if(ICTUS_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(STATUS "Ictus: the fuzzers need clang; sanitized tests only")
    return()
  endif()
  add_custom_target(ictus_fuzzers)
  foreach(name ${ictus_fuzzers})
    set(libs ${ictus_fuzz_${name}_libs})
    list(GET libs 0 first)
    if(NOT TARGET ${first})
      message(STATUS "Ictus: fuzz_${name} skipped (${first} is not built)")
      continue()
    endif()
    add_executable(fuzz_${name} ${ictus_fuzz_${name}_source})
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    if(name IN_LIST ictus_fuzz_torch)
      ictus_link_torch(fuzz_${name} PRIVATE)
    endif()
    if(first STREQUAL "ictus_plugin") # JUCE's module headers, as tests/plugin's test_plugin sees them
      target_include_directories(fuzz_${name} PRIVATE $<TARGET_PROPERTY:ictus_plugin,INCLUDE_DIRECTORIES>)
    endif()
    ictus_warnings(fuzz_${name})
    add_dependencies(ictus_fuzzers fuzz_${name})
    ictus_fuzz_test(${name} $<TARGET_FILE:fuzz_${name}>)
  endforeach()
  # The seed maker: writes the corpus files that need our own writers (checkpoints, states, caches, archives).
  add_executable(fuzz_make_seeds MakeSeeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE ictus_models ictus_diffusion ictus_plugin)
  target_include_directories(fuzz_make_seeds PRIVATE $<TARGET_PROPERTY:ictus_plugin,INCLUDE_DIRECTORIES>)
  ictus_link_torch(fuzz_make_seeds PRIVATE)
  ictus_warnings(fuzz_make_seeds)
  return()
endif()

find_program(ICTUS_CLANGXX clang++)
if(NOT ICTUS_CLANGXX OR NOT ICTUS_FUZZ_IN_CTEST)
  add_test(NAME fuzz.skipped COMMAND sh -c "echo 'fuzz: clang++ not found (apt install clang) or ICTUS_FUZZ_IN_CTEST=OFF: the fuzzers do not run'; exit 77")
  set_tests_properties(fuzz.skipped PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()
# Builds the sanitized tree's fuzzers first: the longest test, so it is given a high cost and starts early.
set(ictus_sanitize_dir ${CMAKE_BINARY_DIR}/sanitize)
add_test(NAME fuzz.build COMMAND ${PROJECT_SOURCE_DIR}/scripts/sanitize.sh --build-dir ${ictus_sanitize_dir} --fuzzers)
set_tests_properties(fuzz.build PROPERTIES FIXTURES_SETUP ictus_fuzzers TIMEOUT 3600 COST 100000)
foreach(name ${ictus_fuzzers})
  ictus_fuzz_test(${name} ${ictus_sanitize_dir}/tests/fuzz/fuzz_${name} FIXTURES_REQUIRED ictus_fuzzers)
endforeach()
