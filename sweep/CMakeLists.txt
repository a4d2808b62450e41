# Sweeps: grids of scene runs, one directory per point, shards (Slurm job arrays), merged tables,
# and the `sweep` scene kind's curves (Fig. 8) tabulated from its trajectory points.
# The points' bodies come from the caller (sweep::Job), so this room depends on no command.
add_library(vibrocoat_sweep grid.cpp sweep.cpp merge.cpp sbatch.cpp circulation_curves.cpp)
target_include_directories(vibrocoat_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_sweep
  PUBLIC vibrocoat_params
  PRIVATE vibrocoat_runs fmt::fmt nlohmann_json::nlohmann_json vibrocoat_warnings)
