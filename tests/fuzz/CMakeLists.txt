# libFuzzer targets (clang only): configured by scripts/hardening.sh in a tree of its own with
# -DDEFORM_BUILD_FUZZ=ON and CMAKE_CXX_COMPILER=clang++-14; the libraries they link are then built
# with -fsanitize=fuzzer-no-link,address,undefined (set in the top-level CMakeLists.txt).
add_executable(fuzz_job_parser ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_job_parser.cpp)
target_link_libraries(fuzz_job_parser PRIVATE deform_job)
set(_fuzz_targets fuzz_job_parser)
foreach(_fmt obj off ply dmat tgf)
  add_executable(fuzz_${_fmt}_reader ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_file_reader.cpp)
  target_link_libraries(fuzz_${_fmt}_reader PRIVATE deform_mesh)
  target_compile_definitions(fuzz_${_fmt}_reader PRIVATE DEFORM_FUZZ_FORMAT="${_fmt}")
  list(APPEND _fuzz_targets fuzz_${_fmt}_reader)
endforeach()
foreach(_t ${_fuzz_targets})
  target_compile_options(${_t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${_t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets DEPENDS ${_fuzz_targets})
