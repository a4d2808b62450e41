# libFuzzer targets (clang only: configure with the `fuzz` preset, which builds everything with
# ASan + UBSan and -fsanitize=fuzzer-no-link). One executable per parser; seeds in
# tests/fuzz/corpus/<name>/ (the scene target also reads tests/app/corpus/); scripts/fuzz.sh runs
# them for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VIBROCOAT_FUZZ needs clang (libFuzzer): use the `fuzz` preset")
endif()
set(targets scene set pose checkpoint)
foreach(index RANGE 1 4)
  math(EXPR i "${index} - 1")
  list(GET targets ${i} name)
  add_executable(fuzz_${name} fuzz_inputs.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE VIBROCOAT_FUZZ_TARGET=${index})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE vibrocoat_app_core vibrocoat_params fmt::fmt
                        vibrocoat_warnings)
endforeach()
