# The Ictus plugin (VST3 + Standalone) on Debian's JUCE 7 (juce-modules-source).
#
# One static library, `ictus_plugin` (JUCE's "shared code" target made by juce_add_plugin), holds every plugin
# source and the JUCE modules, compiled once. The VST3 and Standalone wrappers (ictus_plugin_VST3,
# ictus_plugin_Standalone) and the tests (tests/plugin) all link it. No plugin source includes libtorch: the
# engine is reached only through its torch-free facade (engine/include/ictus/Conductor.h).

find_package(JUCE CONFIG REQUIRED)     # /usr/lib/x86_64-linux-gnu/cmake/JUCE-7.0.5 (juce-modules-source)
# Debian's JUCE leaves the codec and image libraries to the project (README.Debian).
pkg_check_modules(JUCE_SYSTEM_LIBS REQUIRED IMPORTED_TARGET flac vorbis vorbisfile vorbisenc ogg libpng libjpeg zlib)

juce_add_plugin(ictus_plugin
  PRODUCT_NAME "Ictus"
  COMPANY_NAME "Ictus"
  BUNDLE_ID org.ictus.plugin
  DESCRIPTION "Conducts the music it hears (Diffusion-Conductor)"
  PLUGIN_MANUFACTURER_CODE Ictu
  PLUGIN_CODE Ict1
  FORMATS VST3 Standalone
  IS_SYNTH FALSE
  NEEDS_MIDI_INPUT FALSE
  NEEDS_MIDI_OUTPUT FALSE
  IS_MIDI_EFFECT FALSE
  EDITOR_WANTS_KEYBOARD_FOCUS FALSE
  COPY_PLUGIN_AFTER_BUILD FALSE
  VST3_CATEGORIES Fx Analyzer)

target_sources(ictus_plugin PRIVATE
  Source/HostPosition.cpp
  Source/CaptureFifo.cpp
  Source/CaptureTimeline.cpp
  Source/HostTempoMap.cpp
  Source/CaptureCache.cpp
  Source/CaptureWriter.cpp
  Source/ProceduralGenerator.cpp
  Source/EngineGenerator.cpp
  Source/GenerationWorker.cpp
  Source/PluginState.cpp
  Source/StandalonePlayer.cpp
  Source/ExportJob.cpp
  Source/ConductorView.cpp
  Source/RestPose.cpp
  Source/TimelineStrip.cpp
  Source/EditorLayout.cpp
  Source/PluginEditor.cpp
  Source/EditorFiles.cpp
  Source/PluginProcessor.cpp)

target_include_directories(ictus_plugin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Source ${PROJECT_SOURCE_DIR}/engine/include)

target_compile_definitions(ictus_plugin PUBLIC
  JUCE_WEB_BROWSER=0
  JUCE_USE_CURL=0
  JUCE_DISPLAY_SPLASH_SCREEN=0
  JUCE_REPORT_APP_USAGE=0
  JUCE_VST3_CAN_REPLACE_VST2=0
  JUCE_USE_MP3AUDIOFORMAT=0
  JUCE_MODAL_LOOPS_PERMITTED=0
  JUCE_SILENCE_XCODE_15_LINKER_WARNING=1)

# The engine (model loading, streaming mel) and the exporters (painter, glTF, MP4), when they are built.
# ICTUS_PLUGIN_LINK_ENGINE=OFF builds the plugin alone (procedural motion, JUCE drawing, no export): quick to iterate.
option(ICTUS_PLUGIN_LINK_ENGINE "Link the plugin with the engine and the exporters" ON)
# The plugin links the engine's front door alone (ictus_api: ictus/Conductor.h, ictus/ConductorSession.h,
# ictus/Presentation.h) and includes only ictus/... headers of it (tests/plugin's PluginIncludesOnlyTheFacade).
set(ictus_plugin_engine OFF)
if(ICTUS_PLUGIN_LINK_ENGINE AND TARGET ictus_api)
  set(ictus_plugin_engine ON)
  target_link_libraries(ictus_plugin PUBLIC ictus_api)
else()
  target_link_libraries(ictus_plugin PUBLIC ictus_data) # torch-free: the presentation of motion (ictus/Presentation.h)
endif()
set(ictus_plugin_exporters OFF)
if(ICTUS_PLUGIN_LINK_ENGINE AND TARGET ictus_exporters)
  set(ictus_plugin_exporters ON)
  target_link_libraries(ictus_plugin PUBLIC ictus_exporters)
endif()
target_compile_definitions(ictus_plugin PUBLIC
  ICTUS_HAVE_ENGINE=$<BOOL:${ictus_plugin_engine}>
  ICTUS_HAVE_EXPORTERS=$<BOOL:${ictus_plugin_exporters}>)
message(STATUS "Ictus plugin: engine ${ictus_plugin_engine}, exporters ${ictus_plugin_exporters}")

target_link_libraries(ictus_plugin
  PRIVATE
    juce::juce_audio_utils
    juce::juce_audio_processors
    juce::juce_audio_formats
    juce::juce_gui_basics
  PUBLIC
    PkgConfig::JUCE_SYSTEM_LIBS
    juce::juce_recommended_config_flags)
target_compile_options(ictus_plugin PRIVATE -Wall -Wextra -Wno-unused-parameter)

# Sanitized with clang, the .so takes the sanitizers' runtime from the host that loads it (clang links it into
# executables only), so JUCE's -Wl,--no-undefined is lifted for it.
if(ICTUS_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_link_options(ictus_plugin_VST3 PRIVATE -Wl,-z,undefs)
endif()

# Where the built bundle is, for the hosting tests.
get_target_property(ictus_vst3_artefact ictus_plugin_VST3 JUCE_PLUGIN_ARTEFACT_FILE)
set(ICTUS_VST3_BUNDLE "${ictus_vst3_artefact}" CACHE INTERNAL "The built Ictus.vst3 bundle")

# The bundled default model travels inside the .vst3 (Contents/Resources) and next to the Standalone, so that
# neither needs any set-up; checked on every build and copied when resources/models/default.ictus changed.
set(ictus_default_model ${PROJECT_SOURCE_DIR}/resources/models/default.ictus)
if(EXISTS ${ictus_default_model})
  get_target_property(ictus_standalone_artefact ictus_plugin_Standalone JUCE_PLUGIN_ARTEFACT_FILE)
  add_custom_target(ictus_plugin_default_model ALL
    COMMAND ${CMAKE_COMMAND} -E make_directory "${ictus_vst3_artefact}/Contents/Resources"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ictus_default_model} "${ictus_vst3_artefact}/Contents/Resources/default.ictus"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ictus_default_model} "$<PATH:GET_PARENT_PATH,${ictus_standalone_artefact}>/default.ictus"
    COMMENT "Bundling the default model with the VST3 and the Standalone" VERBATIM)
  add_dependencies(ictus_plugin_default_model ictus_plugin_VST3 ictus_plugin_Standalone)
endif()
