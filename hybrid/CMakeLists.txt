add_library(vibrocoat_hybrid
  hybrid_system.cpp
  simulator.cpp
  variational.cpp
  event_isolation.cpp
  cvode/cvode_handles.cpp
  cvode/cvode_backend.cpp
  cvode/short_vector_ops.cpp
  analytic_backend.cpp
  odeint/odeint_backend.cpp
  euler/euler_backend.cpp
  models/work_precision.cpp
  models/drum_tablet.cpp
  models/bouncing_ball.cpp
  models/drum_kinematics.cpp
  models/tablet_run.cpp)

target_include_directories(vibrocoat_hybrid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vibrocoat_hybrid
  PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial fmt::fmt vibrocoat_warnings)

# These files' loops run over a few guards, states, events or vector entries (1-5): GCC's
# vectorized versions only add alias checks and remainder loops there (-3 to -5 % instructions per
# trajectory under callgrind, results bit-identical).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(event_isolation.cpp simulator.cpp models/drum_tablet.cpp
                              cvode/short_vector_ops.cpp
                              PROPERTIES COMPILE_OPTIONS -fno-tree-vectorize)
endif()
