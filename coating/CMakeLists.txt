# coating: the spray on the DEM (issue 10): ray casting, passes, CoV_inter measured and predicted.
add_library(vibrocoat_coating
  ray_cast.cpp
  spray.cpp
  passes.cpp
  renewal.cpp
  coating_observer.cpp)
target_include_directories(vibrocoat_coating PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_coating PUBLIC vibrocoat_dem_lite PRIVATE vibrocoat_warnings)
