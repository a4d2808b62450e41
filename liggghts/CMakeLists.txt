# liggghts: vibrocoat's scenes as LIGGGHTS 3.8 decks (drum mesh, multisphere tablets, dumps) and
# the analysis of an engine's dumped frames with dem_lite's measurements.
add_library(vibrocoat_liggghts
  multisphere_fit.cpp
  drum_mesh.cpp
  dump_format.cpp
  run_manifest.cpp
  deck.cpp
  run_analysis.cpp
  frame_dump.cpp)
target_include_directories(vibrocoat_liggghts PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_liggghts PUBLIC vibrocoat_dem_lite
  PRIVATE nlohmann_json::nlohmann_json vibrocoat_warnings)
