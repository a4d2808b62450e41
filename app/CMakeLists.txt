# The CLI's shared pieces (parameter schema, scene loading, output writers) as a library so that
# tests can drive them; one cmd_*.cpp per subcommand.
add_library(vibrocoat_app_core parameters.cpp output.cpp)
target_include_directories(vibrocoat_app_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(vibrocoat_app_core PRIVATE
  VIBROCOAT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(vibrocoat_app_core PUBLIC CLI11::CLI11 tomlplusplus::tomlplusplus fmt::fmt
  PRIVATE vibrocoat_warnings)

add_executable(vibrocoat
  main.cpp
  cmd_run.cpp
  cmd_trajectory.cpp
  cmd_sweep.cpp
  cmd_bifurcation.cpp
  cmd_bench.cpp
  tablet_scene.cpp
  cmd_dem.cpp
  dem_scene.cpp
  cmd_crosscheck.cpp
  cmd_contact.cpp)
target_compile_definitions(vibrocoat PRIVATE VIBROCOAT_VERSION="${PROJECT_VERSION}")
target_link_libraries(vibrocoat PRIVATE vibrocoat_app_core vibrocoat_hybrid vibrocoat_warnings)
target_link_libraries(vibrocoat PRIVATE vibrocoat_dem_lite)
target_link_libraries(vibrocoat PRIVATE vibrocoat_bifurcation)
set_target_properties(vibrocoat PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
