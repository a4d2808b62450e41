# The CLI's shared pieces (the schema's flags, output writers, interrupts) as a library so that
# tests can drive them; one cmd_*.cpp per subcommand.
add_library(vibrocoat_app_core schema_flags.cpp output.cpp interrupt.cpp output_space.cpp
  tablet_scene.cpp pose.cpp)
target_include_directories(vibrocoat_app_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(vibrocoat_app_core PRIVATE
  VIBROCOAT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(vibrocoat_app_core PUBLIC vibrocoat_params vibrocoat_runs CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json PRIVATE vibrocoat_warnings)

add_executable(vibrocoat
  main.cpp
  cmd_run.cpp
  cmd_trajectory.cpp
  cmd_sweep.cpp
  cmd_bifurcation.cpp
  cmd_bench.cpp
  cmd_dem.cpp
  coating_output.cpp
  cmd_crosscheck.cpp
  cmd_contact.cpp
  cmd_keys.cpp
  measurement_files.cpp
  cmd_analyze.cpp)
target_compile_definitions(vibrocoat PRIVATE VIBROCOAT_VERSION="${PROJECT_VERSION}")
target_link_libraries(vibrocoat PRIVATE vibrocoat_app_core vibrocoat_hybrid vibrocoat_warnings)
target_link_libraries(vibrocoat PRIVATE vibrocoat_dem_lite)
target_link_libraries(vibrocoat PRIVATE vibrocoat_coating)
target_link_libraries(vibrocoat PRIVATE vibrocoat_bifurcation)
target_link_libraries(vibrocoat PRIVATE vibrocoat_sweep)
target_link_libraries(vibrocoat PRIVATE vibrocoat_liggghts)
set_target_properties(vibrocoat PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
