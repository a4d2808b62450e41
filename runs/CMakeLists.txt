# The jobs both the CLI (app/) and the Python package drive: a single-tablet run, a bifurcation
# study, a DEM run (with its coating and wall-impact results) and the cross-check of the single
# tablet against the DEM, from their resolved keys
# (params/), with their summary.json fields, result files, checkpoints and snapshots; the
# work-precision study of the single tablet's backends (its timing, goals and files); and the
# result-file conventions (atomic writes, JSON). Never links app/.
add_library(vibrocoat_runs
  json.cpp
  atomic_file.cpp
  tablet_job.cpp
  tablet_tables.cpp
  tablet_files.cpp
  bifurcation_job.cpp
  crosscheck_job.cpp
  dem_job.cpp
  dem_job_series.cpp
  dem_coating.cpp
  dem_wall_impacts.cpp
  work_precision_job.cpp)
target_include_directories(vibrocoat_runs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_runs
  PUBLIC vibrocoat_params vibrocoat_hybrid vibrocoat_dem_lite vibrocoat_coating
         nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt vibrocoat_warnings)
