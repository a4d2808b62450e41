# The parameter schema: every key's type, range and default, scene files and --set overrides, and
# the mapping from resolved keys to the libraries' configurations. One source for the CLI (app/)
# and the Python package (python/).
add_library(vibrocoat_params
  param_set.cpp
  tablet_keys.cpp
  dem_keys.cpp
  bifurcation_keys.cpp
  crosscheck_keys.cpp
  sweep_keys.cpp
  scene_writer.cpp)
target_include_directories(vibrocoat_params PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_params
  PUBLIC vibrocoat_hybrid vibrocoat_bifurcation vibrocoat_dem_lite vibrocoat_coating
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt vibrocoat_warnings)
