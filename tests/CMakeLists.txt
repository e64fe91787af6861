# GoogleTest suites, one folder per area, each with its own CMakeLists.txt, all run by ctest.
include(GoogleTest)

add_library(ictus_testsupport STATIC support/TestSupport.cpp)
target_include_directories(ictus_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(ictus_testsupport PUBLIC GTest::gtest ictus_core)
target_compile_definitions(ictus_testsupport PUBLIC ICTUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB ictus_test_areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${ictus_test_areas})
  if(NOT area STREQUAL "support" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# A test run leaves the user's audio cache ($XDG_CACHE_HOME/ictus or ~/.cache/ictus) as it was: every test requires
# the fixture ictus_user_cache (ictus_test_cache_properties), whose setup lists that folder (and empties the tests'
# own caches under build/test-cache) before the tests and whose cleanup fails naming what was added, changed or removed.
set(ictus_user_cache_check -DLISTING=${CMAKE_BINARY_DIR}/test-cache/user-cache-before.txt
    -DTEST_CACHES=${CMAKE_BINARY_DIR}/test-cache -P ${PROJECT_SOURCE_DIR}/cmake/IctusUserCacheCheck.cmake)
add_test(NAME ictus.user_cache.before COMMAND ${CMAKE_COMMAND} -DMODE=record ${ictus_user_cache_check})
add_test(NAME ictus.user_cache.untouched COMMAND ${CMAKE_COMMAND} -DMODE=compare ${ictus_user_cache_check})
set_tests_properties(ictus.user_cache.before PROPERTIES FIXTURES_SETUP ictus_user_cache)
set_tests_properties(ictus.user_cache.untouched PROPERTIES FIXTURES_CLEANUP ictus_user_cache)
