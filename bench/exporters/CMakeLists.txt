add_executable(exporters_bench ExportBench.cpp)
target_include_directories(exporters_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/exporters)
target_link_libraries(exporters_bench PRIVATE ictus_exporters benchmark::benchmark)
ictus_warnings(exporters_bench)

# A small program that writes every export of a motion, for trying them in Blender, three.js, players.
add_executable(exporters_demo ExportDemo.cpp)
target_include_directories(exporters_demo PRIVATE ${PROJECT_SOURCE_DIR}/tests/exporters)
target_link_libraries(exporters_demo PRIVATE ictus_exporters)
ictus_warnings(exporters_demo)
