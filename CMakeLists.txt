cmake_minimum_required(VERSION 3.18)
project(deform VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_options(-Wall -Wextra)

option(DEFORM_BUILD_TESTS "Build the Catch2 tests" ON)
option(DEFORM_BUILD_BENCH "Build the benchmarks in scripts/bench" ON)

# Hardening builds (scripts/hardening.sh): DEFORM_SANITIZE=address,undefined instruments every
# target (the test suite under ASan+UBSan); DEFORM_BUILD_FUZZ (clang) adds the libFuzzer targets of
# tests/fuzz and builds the libraries with fuzzer coverage. Both off in the normal build.
set(DEFORM_SANITIZE "" CACHE STRING "sanitizers for every target, e.g. address,undefined")
option(DEFORM_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(DEFORM_SANITIZE)
  add_compile_options(-fsanitize=${DEFORM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DEFORM_SANITIZE})
endif()
if(DEFORM_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# OpenMesh ships no version file (DESIGN.md section 6).
find_package(OpenMesh CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# OpenImageIO's exported target names /usr/include/opencv4, absent without OpenCV.
foreach(_t OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_t})
    get_target_property(_inc ${_t} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc)
      list(FILTER _inc EXCLUDE REGEX "opencv4")
      set_target_properties(${_t} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_inc}")
    endif()
  endif()
endforeach()
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h REQUIRED)
# CGAL (header-only in Debian 12): the constrained Delaunay triangulation of a cage's interior.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5 CONFIG REQUIRED)
find_package(Threads REQUIRED)
set(DEFORM_DATA_DIR "${CMAKE_SOURCE_DIR}/data")  # the data sets the repository carries (data/README.md)

# One static library per module; dependencies run one way:
#   core <- mesh, skinning, planar, raster <- job, diff <- pipeline <- cli
# ISOLATE lists sources of the module built apart, as their own object library linked to ISOLATE_DEPS
# only: the CGAL translation unit is the slowest of the build and needs CGAL's -frounding-math, which
# must not reach the other sources; a change elsewhere in the module does not rebuild it.
function(deform_module name)
  cmake_parse_arguments(M "" "" "DEPS;ISOLATE;ISOLATE_DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/${name}/*.cpp)
  set(_iso)
  foreach(_f ${M_ISOLATE})
    list(REMOVE_ITEM _src ${CMAKE_SOURCE_DIR}/lib/${name}/${_f})
    list(APPEND _iso ${CMAKE_SOURCE_DIR}/lib/${name}/${_f})
  endforeach()
  if(NOT _src)  # a module still without sources builds as an empty library
    set(_src ${CMAKE_BINARY_DIR}/empty_${name}.cpp)
    file(WRITE ${_src} "// empty module\n")
  endif()
  add_library(deform_${name} STATIC ${_src})
  target_include_directories(deform_${name} PUBLIC ${CMAKE_SOURCE_DIR}/lib)
  target_link_libraries(deform_${name} PUBLIC ${M_DEPS})
  if(_iso)
    add_library(deform_${name}_isolated OBJECT ${_iso})
    target_include_directories(deform_${name}_isolated PRIVATE ${CMAKE_SOURCE_DIR}/lib)
    target_link_libraries(deform_${name}_isolated PRIVATE ${M_DEPS} ${M_ISOLATE_DEPS})
    target_sources(deform_${name} PRIVATE $<TARGET_OBJECTS:deform_${name}_isolated>)
    foreach(_d ${M_ISOLATE_DEPS})  # link only: their compile flags stay in the isolated sources
      target_link_libraries(deform_${name} PRIVATE $<LINK_ONLY:${_d}>)
    endforeach()
  endif()
endfunction()

deform_module(core DEPS Eigen3::Eigen Threads::Threads)
target_compile_definitions(deform_core PUBLIC DEFORM_VERSION="${PROJECT_VERSION}")
deform_module(mesh DEPS deform_core OpenMeshCore OpenMeshTools)
deform_module(skinning DEPS deform_core deform_mesh)
target_include_directories(deform_skinning PUBLIC ${SPECTRA_INCLUDE_DIR})
deform_module(planar DEPS deform_core ISOLATE triangulate_cage.cpp ISOLATE_DEPS CGAL::CGAL)
deform_module(conformal DEPS deform_core deform_planar)
deform_module(raster DEPS deform_core OpenImageIO::OpenImageIO)
deform_module(diff DEPS deform_core deform_mesh deform_raster nlohmann_json::nlohmann_json)
deform_module(job DEPS deform_core nlohmann_json::nlohmann_json)
deform_module(pipeline DEPS deform_core deform_mesh deform_skinning deform_planar deform_raster deform_job)

file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.cpp)
add_executable(deform ${_cli_src})
target_link_libraries(deform PRIVATE deform_pipeline deform_diff CLI11::CLI11)
target_include_directories(deform PRIVATE ${CMAKE_SOURCE_DIR})

if(DEFORM_BUILD_TESTS)
  find_package(Catch2 2 CONFIG REQUIRED)
  enable_testing()
  add_library(deform_test_main STATIC tests/test_main.cpp)
  target_link_libraries(deform_test_main PUBLIC Catch2::Catch2)
  target_compile_definitions(deform_test_main PUBLIC
    DEFORM_DATA="${DEFORM_DATA_DIR}"
    DEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    DEFORM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # tests/<module>/*.cpp -> one executable test_<module>, registered with ctest.
  foreach(m core mesh skinning planar conformal raster diff job pipeline cli robustness)
    file(GLOB _tsrc CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${m}/*.cpp)
    if(_tsrc)
      add_executable(test_${m} ${_tsrc})
      if(m STREQUAL "cli" OR m STREQUAL "robustness")
        target_link_libraries(test_${m} PRIVATE deform_test_main deform_pipeline deform_diff)
        add_dependencies(test_${m} deform)
        target_compile_definitions(test_${m} PRIVATE DEFORM_EXE="$<TARGET_FILE:deform>" DEFORM_VERSION_STRING="${PROJECT_VERSION}")
        target_include_directories(test_${m} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
      else()
        target_link_libraries(test_${m} PRIVATE deform_test_main deform_${m})
      endif()
      add_test(NAME ${m} COMMAND test_${m} --order lex WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    endif()
  endforeach()
endif()

if(DEFORM_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/scripts/bench/CMakeLists.txt)
  add_subdirectory(scripts/bench)
endif()

# Farm integration tests (tests/farm/, docs/FARM.md): shell scripts driving the deform executable.
# farm_slurm starts a single-node Slurm cluster and skips (77) with a message where it cannot.
if(DEFORM_BUILD_TESTS)
  add_test(NAME farm_task_safety COMMAND bash ${CMAKE_SOURCE_DIR}/tests/farm/task_safety.sh $<TARGET_FILE:deform> ${CMAKE_SOURCE_DIR})
  add_test(NAME farm_slurm COMMAND bash ${CMAKE_SOURCE_DIR}/tests/farm/slurm_farm.sh $<TARGET_FILE:deform> ${CMAKE_SOURCE_DIR})
  set_tests_properties(farm_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)
  set_tests_properties(farm_task_safety PROPERTIES TIMEOUT 300)
endif()

if(DEFORM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
