# Plugin tests, headless (run under xvfb-run so that editors can be created).
#   test_plugin      : the processor, capture, worker, state and editor, linked with the plugin's static library.
#   test_plugin_vst3 : the built Ictus.vst3 loaded through JUCE's VST3 hosting, as JUCE-based hosts load it.
if(NOT TARGET ictus_plugin)
  return()
endif()
find_program(ICTUS_XVFB_RUN xvfb-run)
set(ictus_xvfb)
if(ICTUS_XVFB_RUN)
  set(ictus_xvfb ${ICTUS_XVFB_RUN} -a -s "-screen 0 1280x1024x24")
endif()

add_executable(test_plugin
  ProcessorTests.cpp StateTests.cpp CacheTests.cpp ParserSafetyTests.cpp EditorTests.cpp TimelineTests.cpp EditorScreenshot.cpp MatrixTests.cpp ExportTests.cpp HostTempoTests.cpp BeatTests.cpp BeatPathTests.cpp RefineTests.cpp LifetimeTests.cpp
  AllocationCounter.cpp)
target_link_libraries(test_plugin PRIVATE ictus_plugin ictus_testsupport GTest::gtest_main)
target_include_directories(test_plugin PRIVATE $<TARGET_PROPERTY:ictus_plugin,INCLUDE_DIRECTORIES>)
ictus_warnings(test_plugin)
add_test(NAME plugin.processor COMMAND ${ictus_xvfb} $<TARGET_FILE:test_plugin>)
ictus_test_cache_properties(plugin_processor_cache plugin.processor)
set_tests_properties(plugin.processor PROPERTIES TIMEOUT 600 RESOURCE_LOCK ictus_xvfb ${plugin_processor_cache})

juce_add_console_app(test_plugin_vst3 PRODUCT_NAME "IctusVst3HostTest")
target_sources(test_plugin_vst3 PRIVATE Vst3HostTests.cpp ${PROJECT_SOURCE_DIR}/plugin/Source/PluginState.cpp)
target_include_directories(test_plugin_vst3 PRIVATE ${PROJECT_SOURCE_DIR}/plugin/Source ${PROJECT_SOURCE_DIR}/engine)
target_compile_definitions(test_plugin_vst3 PRIVATE
  JUCE_PLUGINHOST_VST3=1 JUCE_WEB_BROWSER=0 JUCE_USE_CURL=0 JUCE_DISPLAY_SPLASH_SCREEN=0 JUCE_MODAL_LOOPS_PERMITTED=1
  ICTUS_VST3_BUNDLE="${ICTUS_VST3_BUNDLE}")
find_package(X11 REQUIRED)
target_link_libraries(test_plugin_vst3 PRIVATE
  juce::juce_audio_processors juce::juce_recommended_config_flags X11::X11 GTest::gtest_main
  ictus_beat_consistency ictus_data) # torch-free: the host test checks the shown motion's beats without linking libtorch
add_dependencies(test_plugin_vst3 ictus_plugin_VST3)
if(TARGET ictus_plugin_default_model)
  add_dependencies(test_plugin_vst3 ictus_plugin_default_model)
endif()
add_test(NAME plugin.vst3 COMMAND ${ictus_xvfb} $<TARGET_FILE:test_plugin_vst3> WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
ictus_test_cache_properties(plugin_vst3_cache plugin.vst3)
set_tests_properties(plugin.vst3 PROPERTIES TIMEOUT 900 RESOURCE_LOCK ictus_xvfb ${plugin_vst3_cache})

# The plugin includes only the engine's front door (ictus/...), as its CMakeLists.txt says it links only that.
add_test(NAME plugin.IncludesOnlyTheEngineFrontDoor COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check-facade.sh ${PROJECT_SOURCE_DIR}/plugin/Source)
