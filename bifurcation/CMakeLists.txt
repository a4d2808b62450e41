# bifurcation: Poincare maps, periodic orbits, continuation, orbit diagrams (issue 4).
# The generic machinery and the flat-wall limit need no hybrid model; only the drum's
# frozen-position map links vibrocoat_hybrid.
add_library(vibrocoat_bifurcation_core
  shooting.cpp
  continuation.cpp
  orbit_diagram.cpp
  flat_wall.cpp
  pd_boundary.cpp
  analysis.cpp)
target_include_directories(vibrocoat_bifurcation_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_bifurcation_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE Boost::headers fmt::fmt vibrocoat_warnings)

add_library(vibrocoat_bifurcation
  drum_frozen_map.cpp
  hybrid_boundaries.cpp
  local_circulation.cpp)
target_link_libraries(vibrocoat_bifurcation
  PUBLIC vibrocoat_bifurcation_core vibrocoat_hybrid
  PRIVATE Boost::headers fmt::fmt vibrocoat_warnings)
