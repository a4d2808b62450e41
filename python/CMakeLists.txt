# The Python package `vibrocoat`: one <room>_py.cpp per library room, each a thin layer that
# converts and calls (STYLE.md, "Python bindings"). The package is assembled in
# <build>/python/vibrocoat/ (importable with PYTHONPATH=<build>/python) and `cmake --install`
# puts it into the interpreter's site directory (VIBROCOAT_PYTHON_INSTALL_DIR).
pybind11_add_module(vibrocoat_python MODULE NO_EXTRAS
  module.cpp
  params_py.cpp
  hybrid_py.cpp
  bifurcation_py.cpp
  dem_py.cpp
  runs_py.cpp
  sweep_py.cpp)
set_target_properties(vibrocoat_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/vibrocoat)
target_include_directories(vibrocoat_python PRIVATE ${PROJECT_SOURCE_DIR})
# Only the libraries, never app/.
target_link_libraries(vibrocoat_python PRIVATE
  vibrocoat_sweep vibrocoat_runs vibrocoat_params vibrocoat_hybrid vibrocoat_bifurcation vibrocoat_dem_lite
  vibrocoat_coating nlohmann_json::nlohmann_json
  fmt::fmt vibrocoat_warnings)

# The pure-Python part of the package, copied beside the extension.
file(GLOB VIBROCOAT_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vibrocoat/*.py)
foreach(src IN LISTS VIBROCOAT_PY_SOURCES)
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${PROJECT_BINARY_DIR}/python/vibrocoat/${name} COPYONLY)
endforeach()

if(NOT VIBROCOAT_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c
                  "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(VIBROCOAT_PYTHON_INSTALL_DIR ${site} CACHE PATH "Where cmake --install puts the vibrocoat package")
endif()
install(TARGETS vibrocoat_python LIBRARY DESTINATION ${VIBROCOAT_PYTHON_INSTALL_DIR}/vibrocoat)
install(FILES ${VIBROCOAT_PY_SOURCES} DESTINATION ${VIBROCOAT_PYTHON_INSTALL_DIR}/vibrocoat)

# The pytest suite, on the build tree's package and CLI (not for sanitizer builds: an ASan
# module cannot load into a plain python3).
add_test(NAME python_pytest
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_pytest PROPERTIES
  LABELS python
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VIBROCOAT_CLI=$<TARGET_FILE:vibrocoat>;VIBROCOAT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
