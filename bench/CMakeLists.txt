# Google Benchmark programs (speed goals live here, never in unit tests).
add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE vibrocoat_dem_lite benchmark::benchmark vibrocoat_warnings)
add_executable(bench_work_precision work_precision.cpp)
target_link_libraries(bench_work_precision PRIVATE vibrocoat_hybrid benchmark::benchmark vibrocoat_warnings)
add_executable(bench_orbit_diagram bench_orbit_diagram.cpp)
target_link_libraries(bench_orbit_diagram PRIVATE vibrocoat_bifurcation benchmark::benchmark
  vibrocoat_warnings)
add_executable(bench_contact bench_contact.cpp)
target_link_libraries(bench_contact PRIVATE vibrocoat_dem_lite benchmark::benchmark vibrocoat_warnings)
add_executable(coating_convergence coating_convergence.cpp)
target_link_libraries(coating_convergence PRIVATE vibrocoat_coating fmt::fmt vibrocoat_warnings)
add_executable(dem_steps dem_steps.cpp)
target_link_libraries(dem_steps PRIVATE vibrocoat_dem_lite vibrocoat_warnings)
