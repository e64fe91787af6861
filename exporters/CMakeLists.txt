# Exporters: torch-free, JUCE-free static libraries the CLI and the plugin link.
#   ictus_painter   : ConductorPainter (Cairo), the one drawing code for the video and the plugin editor.
#   ictus_exporters : glTF (tinygltf), MP4 (FFmpeg libraries), raw .npy/CSV/JSON; links ictus_painter.
# Headers are included as "exporters/<Header>.h" or "<Header>.h" (both folders are on the include path).

add_library(ictus_painter STATIC ConductorPainter.cpp ExportControl.cpp)
target_include_directories(ictus_painter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
target_link_libraries(ictus_painter PUBLIC ictus_core PkgConfig::CAIRO)
ictus_warnings(ictus_painter)

add_library(ictus_exporters STATIC
  GltfRig.cpp GltfMesh.cpp GltfBinary.cpp GltfExporter.cpp TinyGltf.cpp
  VideoExporter.cpp MusicFeed.cpp VideoEncoder.cpp RawExporter.cpp MotionReader.cpp BeatExporter.cpp)
target_link_libraries(ictus_exporters PUBLIC ictus_painter ictus_audio ictus_data PkgConfig::FFMPEG nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(ictus_exporters PUBLIC TINYGLTF_NO_STB_IMAGE TINYGLTF_NO_STB_IMAGE_WRITE TINYGLTF_NO_EXTERNAL_IMAGE)
ictus_warnings(ictus_exporters)
set_source_files_properties(TinyGltf.cpp PROPERTIES COMPILE_OPTIONS "-w")
set_source_files_properties(GltfExporter.cpp PROPERTIES COMPILE_DEFINITIONS "ICTUS_VERSION=\"${PROJECT_VERSION}\"")
