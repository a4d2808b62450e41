# One doctest executable per module (tests/<module>/), sharing tests/main.cpp; each registered
# with ctest. Slow suites carry the ctest label "slow" and are left out of the sanitizer run.
add_library(vibrocoat_test_main OBJECT main.cpp)
target_link_libraries(vibrocoat_test_main PUBLIC doctest::doctest)

function(vibrocoat_test name)
  cmake_parse_arguments(T "SLOW" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:vibrocoat_test_main>)
  target_link_libraries(${name} PRIVATE doctest::doctest ${T_LIBS} vibrocoat_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "VIBROCOAT_BIN=$<TARGET_FILE:vibrocoat>;VIBROCOAT_SOURCE=${PROJECT_SOURCE_DIR}")
  if(T_SLOW)
    set_tests_properties(${name} PROPERTIES LABELS slow)
  endif()
endfunction()

vibrocoat_test(test_hybrid
  SOURCES hybrid/test_time_point.cpp hybrid/test_bouncing_ball.cpp hybrid/test_drum_tablet.cpp
          hybrid/test_hard_cases.cpp hybrid/test_backends.cpp
  LIBS vibrocoat_hybrid SUNDIALS::cvode fmt::fmt)
vibrocoat_test(test_app SOURCES app/test_cli.cpp app/test_cli_contact.cpp LIBS vibrocoat_app_core fmt::fmt)
vibrocoat_test(test_bifurcation
  SOURCES bifurcation/test_machinery.cpp bifurcation/test_flat_wall.cpp
          bifurcation/test_drum_map.cpp bifurcation/test_cli_bifurcation.cpp
  LIBS vibrocoat_bifurcation)
vibrocoat_test(test_dem_lite
  SOURCES dem_lite/test_contact.cpp dem_lite/test_neighbor.cpp dem_lite/test_world.cpp
          dem_lite/test_measurements.cpp dem_lite/test_biconvex_mass.cpp
          dem_lite/test_biconvex_contact.cpp
  LIBS vibrocoat_dem_lite)
vibrocoat_test(test_dem_lite_slow SLOW SOURCES dem_lite/test_slow.cpp LIBS vibrocoat_dem_lite)
vibrocoat_test(test_dem_biconvex SOURCES dem_lite/test_biconvex_world.cpp LIBS vibrocoat_dem_lite)
