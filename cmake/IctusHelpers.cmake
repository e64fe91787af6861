# Helpers shared by every part of the build.

# Warnings for our own code.
function(ictus_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
endfunction()

# One precompiled <torch/torch.h> shared by every target that uses libtorch (compile time matters: see README).
add_library(ictus_torch_pch OBJECT ${CMAKE_CURRENT_LIST_DIR}/TorchPch.cpp)
target_link_libraries(ictus_torch_pch PUBLIC ${TORCH_LIBRARIES})
target_precompile_headers(ictus_torch_pch PRIVATE <torch/torch.h>)
target_compile_options(ictus_torch_pch PRIVATE -Wall -Wextra -Wno-unused-parameter)

# Link libtorch and reuse the shared precompiled header.
function(ictus_link_torch target visibility)
  target_link_libraries(${target} ${visibility} ${TORCH_LIBRARIES})
  target_precompile_headers(${target} REUSE_FROM ictus_torch_pch)
endfunction()

# An engine module: a static library engine/<name>/ with headers included as "<name>/Header.h".
function(ictus_engine_module name)
  cmake_parse_arguments(ARG "TORCH" "" "SOURCES;DEPS" ${ARGN})
  add_library(ictus_${name} STATIC ${ARG_SOURCES})
  target_include_directories(ictus_${name} PUBLIC ${PROJECT_SOURCE_DIR}/engine/include ${PROJECT_SOURCE_DIR}/engine)
  target_link_libraries(ictus_${name} PUBLIC ${ARG_DEPS})
  if(ARG_TORCH)
    ictus_link_torch(ictus_${name} PUBLIC)
    if(NOT name STREQUAL "core_torch")
      target_link_libraries(ictus_${name} PUBLIC ictus_core_torch)
    endif()
  endif()
  ictus_warnings(ictus_${name})
endfunction()

# The ctest properties every test gets: its own audio cache folder under the build tree (ICTUS_CACHE_DIR, never
# the user's ~/.cache/ictus) and the fixture that checks the user's cache is left untouched (tests/CMakeLists.txt).
function(ictus_test_cache_properties out name)
  set(${out} ENVIRONMENT "ICTUS_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache/${name}" FIXTURES_REQUIRED ictus_user_cache PARENT_SCOPE)
endfunction()

# A GoogleTest executable registered with ctest. Tests find the repository (and ../shared) via ICTUS_SOURCE_DIR.
function(ictus_add_test name)
  cmake_parse_arguments(ARG "TORCH" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} ictus_testsupport GTest::gtest_main)
  if(ARG_TORCH)
    ictus_link_torch(${name} PRIVATE)
    target_link_libraries(${name} PRIVATE ictus_core_torch)
  endif()
  ictus_warnings(${name})
  ictus_test_cache_properties(cache_properties ${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1800 ${cache_properties})
endfunction()

# Sources of a torch target that do not include libtorch: loading the big precompiled header costs them ~10 s each.
function(ictus_skip_pch)
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endfunction()
