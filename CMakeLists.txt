cmake_minimum_required(VERSION 3.25)
project(vibrocoat VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VIBROCOAT_WERROR "Treat warnings as errors" OFF)
option(VIBROCOAT_BENCH "Build the Google Benchmark programs" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial)
find_package(Eigen3 REQUIRED)
find_package(fmt REQUIRED)
find_package(doctest REQUIRED)
find_package(Boost REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(OpenMP REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(vibrocoat_warnings INTERFACE)
target_compile_options(vibrocoat_warnings INTERFACE -Wall -Wextra -Wpedantic
  -Wno-missing-field-initializers
  $<$<BOOL:${VIBROCOAT_WERROR}>:-Werror>)

add_subdirectory(hybrid)
add_subdirectory(bifurcation)
add_subdirectory(dem_lite)
add_subdirectory(coating)
add_subdirectory(params)
add_subdirectory(runs)
add_subdirectory(sweep)
add_subdirectory(app)

enable_testing()
add_subdirectory(tests)
if(VIBROCOAT_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
