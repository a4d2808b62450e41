# dem_lite: a light, fast DEM of the vibratory coater (issue 5). Depends on nothing else of the
# project; OpenMP for the force loops.
add_library(vibrocoat_dem_lite
  config.cpp
  contact_law.cpp
  walls.cpp
  neighbor_list.cpp
  world.cpp
  measurements.cpp
  series_statistics.cpp
  simulation.cpp
  wall_impacts.cpp
  vtk.cpp
  biconvex_mass.cpp
  biconvex_contact.cpp
  contact_query.cpp
  checkpoint_container.cpp
  checkpoint_checks.cpp
  watchdog.cpp
  topology.cpp)
target_include_directories(vibrocoat_dem_lite PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_dem_lite PUBLIC OpenMP::OpenMP_CXX PRIVATE fmt::fmt vibrocoat_warnings)
# sqrt without the errno branch (results are the same IEEE values; errno is never read).
target_compile_options(vibrocoat_dem_lite PRIVATE -fno-math-errno)
