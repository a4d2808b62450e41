# One doctest executable per module (tests/<module>/), sharing tests/main.cpp. Each doctest case is
# its own ctest test ("<executable>: <case name>", found by doctest_discover_tests after the
# build), so a failure names its case. Slow suites carry the ctest label "slow" and are left out of
# the sanitizer run.
include(doctest)
add_library(vibrocoat_test_main OBJECT main.cpp)
target_link_libraries(vibrocoat_test_main PUBLIC doctest::doctest)
target_link_libraries(vibrocoat_test_main PUBLIC nlohmann_json::nlohmann_json)

# SLOW labels the whole executable; SLOW_CASES labels only the cases whose names begin with one
# of the given texts.
function(vibrocoat_test name)
  cmake_parse_arguments(T "SLOW" "" "SOURCES;LIBS;SLOW_CASES" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:vibrocoat_test_main>)
  target_link_libraries(${name} PRIVATE doctest::doctest nlohmann_json::nlohmann_json ${T_LIBS}
                        vibrocoat_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # The discovered tests get their environment and label from a per-target include file run after
  # the discovery script (doctest_discover_tests' PROPERTIES cannot carry a list-valued ENVIRONMENT).
  doctest_discover_tests(${name} TEST_PREFIX "${name}:" TEST_LIST ${name}_TESTS)
  set(label "")
  if(T_SLOW)
    set(label "LABELS slow")
  endif()
  set(slow_cases "")
  foreach(prefix IN LISTS T_SLOW_CASES)
    string(APPEND slow_cases "
  foreach(t IN LISTS ${name}_TESTS)
    string(FIND \"\${t}\" [==[${name}:${prefix}]==] at)
    if(at EQUAL 0)
      set_tests_properties(\"\${t}\" PROPERTIES LABELS slow)
    endif()
  endforeach()")
  endforeach()
  file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/${name}_properties.cmake" CONTENT
"if(${name}_TESTS)
  set_tests_properties(\${${name}_TESTS} PROPERTIES ENVIRONMENT
    \"VIBROCOAT_BIN=$<TARGET_FILE:vibrocoat>;VIBROCOAT_SOURCE=${PROJECT_SOURCE_DIR}\" ${label})${slow_cases}
else()
  add_test(${name}_NOT_DISCOVERED ${CMAKE_COMMAND} -E false)
endif()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               "${CMAKE_CURRENT_BINARY_DIR}/${name}_properties.cmake")
endfunction()

vibrocoat_test(test_hybrid
  SOURCES hybrid/test_time_point.cpp hybrid/test_bouncing_ball.cpp hybrid/test_drum_tablet.cpp
          hybrid/test_hard_cases.cpp hybrid/test_backends.cpp hybrid/test_slide_oracle.cpp
          hybrid/test_guard_spans.cpp hybrid/test_short_vector_ops.cpp hybrid/test_impact_friction.cpp
  LIBS vibrocoat_hybrid SUNDIALS::cvode SUNDIALS::nvecserial fmt::fmt)
vibrocoat_test(test_app SOURCES app/test_cli.cpp app/test_fuzz.cpp app/test_cli_contact.cpp
          app/test_docs.cpp app/test_tablet_stream.cpp app/test_cli_long_runs.cpp
          app/test_interrupt.cpp app/test_cli_dem_frames.cpp
  LIBS vibrocoat_app_core fmt::fmt)
vibrocoat_test(test_app_memory SLOW SOURCES app/test_cli_memory.cpp LIBS fmt::fmt)
vibrocoat_test(test_bifurcation
  SOURCES bifurcation/test_machinery.cpp bifurcation/test_flat_wall.cpp
          bifurcation/test_drum_map.cpp bifurcation/test_cli_bifurcation.cpp
          bifurcation/test_saltation.cpp bifurcation/test_finite_mu.cpp
          bifurcation/test_restitution.cpp bifurcation/test_grazing_sides.cpp
          bifurcation/test_corrector.cpp bifurcation/test_border_crossing.cpp
          bifurcation/test_stick_slip.cpp
  LIBS vibrocoat_bifurcation
  # 0.7 s in the release build; several seconds in the sanitizer build, where the bifurcation it
  # stops runs instrumented: left to the release suite.
  SLOW_CASES "SIGINT during vibrocoat bifurcation")
vibrocoat_test(test_dem_lite
  SOURCES dem_lite/test_contact.cpp dem_lite/test_neighbor.cpp dem_lite/test_world.cpp
          dem_lite/test_measurements.cpp dem_lite/test_biconvex_mass.cpp
          dem_lite/test_biconvex_contact.cpp dem_lite/test_robustness.cpp
          dem_lite/test_spin_barrier.cpp dem_lite/test_settled_cache.cpp
          dem_lite/test_wall_impacts.cpp dem_lite/test_checkpoint_checks.cpp
          dem_lite/test_series_statistics.cpp dem_lite/test_checkpoint_readers.cpp
  LIBS vibrocoat_dem_lite)
vibrocoat_test(test_dem_lite_slow SLOW SOURCES dem_lite/test_slow.cpp dem_lite/test_reservoir_bimodality.cpp
  LIBS vibrocoat_dem_lite)
vibrocoat_test(test_reference SOURCES reference/test_reference.cpp
  LIBS vibrocoat_bifurcation vibrocoat_hybrid)
vibrocoat_test(test_coating
  SOURCES coating/test_ray_cast.cpp coating/test_renewal.cpp coating/test_passes.cpp
          coating/test_observer.cpp coating/test_cli_spray.cpp coating/test_renewal_convergence.cpp
          coating/test_observer_checkpoint.cpp
  LIBS vibrocoat_coating)
vibrocoat_test(test_dem_biconvex SOURCES dem_lite/test_biconvex_world.cpp LIBS vibrocoat_dem_lite)
vibrocoat_test(test_runs SOURCES runs/test_dem_job.cpp runs/test_crosscheck_job.cpp
          runs/test_work_precision_job.cpp LIBS vibrocoat_runs fmt::fmt)
vibrocoat_test(test_sweep SOURCES sweep/test_grid.cpp sweep/test_cli_sweep.cpp sweep/test_cli_sweep_dem.cpp
          sweep/test_circulation_curves.cpp
  LIBS vibrocoat_sweep vibrocoat_runs vibrocoat_params)
# The real Slurm test starts its own one-node cluster; exit 77 (skip) where slurm-wlm is absent.
add_executable(test_slurm sweep/test_slurm.cpp)
target_link_libraries(test_slurm PRIVATE doctest::doctest fmt::fmt vibrocoat_warnings)
target_include_directories(test_slurm PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME "test_slurm: a 6-point sweep as a Slurm job array merges to the local run's table"
         COMMAND test_slurm)
set_tests_properties("test_slurm: a 6-point sweep as a Slurm job array merges to the local run's table"
  PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 300
  ENVIRONMENT "VIBROCOAT_BIN=$<TARGET_FILE:vibrocoat>;VIBROCOAT_SOURCE=${PROJECT_SOURCE_DIR}")
vibrocoat_test(test_liggghts
  SOURCES liggghts/test_multisphere_fit.cpp liggghts/test_drum_mesh.cpp liggghts/test_deck.cpp
          liggghts/test_dump_format.cpp liggghts/test_run_analysis.cpp liggghts/test_cli_analyze.cpp
          liggghts/test_run_manifest.cpp
  LIBS vibrocoat_liggghts)
# The real engine (liggghts, mpirun): one ctest test, SKIPPED (exit 77) where they are absent.
add_executable(test_liggghts_engine liggghts/test_liggghts_engine.cpp)
target_link_libraries(test_liggghts_engine PRIVATE doctest::doctest nlohmann_json::nlohmann_json
                      vibrocoat_liggghts vibrocoat_warnings)
target_include_directories(test_liggghts_engine PRIVATE ${PROJECT_SOURCE_DIR})
add_test(NAME test_liggghts_engine COMMAND test_liggghts_engine)
set_tests_properties(test_liggghts_engine PROPERTIES SKIP_RETURN_CODE 77 LABELS slow ENVIRONMENT
  "VIBROCOAT_BIN=$<TARGET_FILE:vibrocoat>;VIBROCOAT_SOURCE=${PROJECT_SOURCE_DIR}")
