# The engine: JUCE-free, on libtorch. One static library per module; `ictus_engine` is all of them.
# Modules include each other's headers as "module/Header.h" (engine/ is the include root).

add_subdirectory(core)
foreach(module audio data beats models diffusion metrics api)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

add_library(ictus_engine INTERFACE)
foreach(module core core_torch audio data loader beats models diffusion diffusion_training beat_consistency metrics api)
  if(TARGET ictus_${module})
    target_link_libraries(ictus_engine INTERFACE ictus_${module})
  endif()
endforeach()
