ictus_add_test(exporters_tests
  SOURCES ExporterTestSupport.cpp GltfTest.cpp PainterTest.cpp VideoTest.cpp RawTest.cpp MotionReaderTest.cpp BeatExporterTest.cpp
  LIBS ictus_exporters glm::glm)
target_include_directories(exporters_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
