# GoogleTest suites, one folder per area, each with its own CMakeLists.txt, all run by ctest.
include(GoogleTest)

add_library(ictus_testsupport STATIC support/TestSupport.cpp)
target_include_directories(ictus_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(ictus_testsupport PUBLIC GTest::gtest)
target_compile_definitions(ictus_testsupport PUBLIC ICTUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB ictus_test_areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${ictus_test_areas})
  if(NOT area STREQUAL "support" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
