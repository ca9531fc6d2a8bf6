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
# OpenMesh ships no version file (docs/DESIGN.md section 6).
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
find_package(Imath CONFIG REQUIRED)  # half floats of the EXR rows (lib/raster/exr_file.cpp)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h REQUIRED)
# CGAL (header-only in Debian 12): the constrained Delaunay triangulation of a cage's interior.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5 CONFIG REQUIRED)
find_package(Threads REQUIRED)
set(DEFORM_DATA_DIR "${CMAKE_SOURCE_DIR}/data")  # the data sets the repository carries (data/README.md)

# One static library per module, one module per folder: every lib/<module>/ builds as deform_<module>
# from its *.cpp files, with the dependencies its own lib/<module>/module.cmake names (a folder without
# one depends on core only), so a new folder cannot silently not build. Dependencies run one way:
#   core <- mesh, skinning, rig, planar, raster <- conformal; job, stage_cache, diff
#     <- skeletal_job, planar_job <- pipeline (the driver) <- farm <- cli
# and a cycle among the modules stops the configure (CMake itself would link a cycle of static
# libraries without a word).
# ISOLATE lists sources of the module built apart, as their own object library linked to ISOLATE_DEPS
# only: the CGAL translation unit is the slowest of the build and needs CGAL's -frounding-math, which
# must not reach the other sources; a change elsewhere in the module does not rebuild it.
function(deform_module name)
  cmake_parse_arguments(M "" "" "DEPS;ISOLATE;ISOLATE_DEPS" ${ARGN})
  if(DEFINED DEFORM_MODULE_FOLDER AND NOT name STREQUAL DEFORM_MODULE_FOLDER)
    message(FATAL_ERROR "lib/${DEFORM_MODULE_FOLDER}/module.cmake declares module '${name}': it must be named after its folder")
  endif()
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/${name}/*.cpp)
  set(_iso)
  foreach(_f ${M_ISOLATE})
    if(NOT EXISTS ${CMAKE_SOURCE_DIR}/lib/${name}/${_f})
      message(FATAL_ERROR "lib/${name}/module.cmake isolates ${_f}, which does not exist")
    endif()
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
  set(_mods)  # the module's dependencies among the modules, for the cycle check
  foreach(_d ${M_DEPS} ${M_ISOLATE_DEPS})
    if(_d MATCHES "^deform_(.+)$")
      list(APPEND _mods ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY DEFORM_MODULE_DEPS_${name} "${_mods}")
  set_property(GLOBAL APPEND PROPERTY DEFORM_MODULES ${name})
endfunction()

# Depth-first walk of the module dependencies; `path` is the chain that led to `name`.
function(deform_check_module_cycles name path)
  if(name IN_LIST path)
    list(APPEND path ${name})
    string(REPLACE ";" " -> " _chain "${path}")
    message(FATAL_ERROR "module dependency cycle: ${_chain}")
  endif()
  get_property(_known GLOBAL PROPERTY DEFORM_MODULES)
  if(NOT name IN_LIST _known)
    message(FATAL_ERROR "a module depends on deform_${name}, but lib/${name}/ does not exist")
  endif()
  list(APPEND path ${name})
  get_property(_deps GLOBAL PROPERTY DEFORM_MODULE_DEPS_${name})
  foreach(_d ${_deps})
    deform_check_module_cycles(${_d} "${path}")
  endforeach()
endfunction()

# The image I/O plugin (lib/raster/image_io_plugin.hpp, docs/DESIGN.md section 6): OpenImageIO behind
# a small interface in libdeform_image_io.so, opened with dlopen only by a process that reads or
# writes an image, so that the rest start without OpenImageIO's dependency chain (~0.4 s). It is
# built beside the deform executable, where lib/raster/image_io.cpp looks for it first; deform_raster
# depends on it so that building any target that can load it builds it.
add_library(deform_image_io MODULE ${CMAKE_SOURCE_DIR}/plugins/image_io/image_io_plugin.cpp)
target_include_directories(deform_image_io PRIVATE ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(deform_image_io PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(deform_image_io PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

file(GLOB _module_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/*)
foreach(_dir ${_module_dirs})
  if(IS_DIRECTORY ${_dir})
    get_filename_component(DEFORM_MODULE_FOLDER ${_dir} NAME)
    if(EXISTS ${_dir}/module.cmake)
      include(${_dir}/module.cmake)
    else()
      deform_module(${DEFORM_MODULE_FOLDER} DEPS deform_core)
    endif()
  endif()
endforeach()
unset(DEFORM_MODULE_FOLDER)
get_property(_modules GLOBAL PROPERTY DEFORM_MODULES)
foreach(_m ${_modules})
  deform_check_module_cycles(${_m} "")
endforeach()

file(GLOB _cli_src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.cpp)
add_executable(deform ${_cli_src})
target_link_libraries(deform PRIVATE deform_farm deform_pipeline deform_diff CLI11::CLI11)
target_include_directories(deform PRIVATE ${CMAKE_SOURCE_DIR})

if(DEFORM_BUILD_TESTS)
  find_package(Catch2 2 CONFIG REQUIRED)
  enable_testing()
  add_library(deform_test_main STATIC tests/test_main.cpp)
  target_link_libraries(deform_test_main PUBLIC Catch2::Catch2)
  target_compile_definitions(deform_test_main PUBLIC
    DEFORM_DATA="${DEFORM_DATA_DIR}"
    DEFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # tests write only into scratch folders (tests/support/scratch.hpp)
  # tests/<folder>/*.cpp -> one executable test_<folder>, registered with ctest, for every folder of
  # tests/. A folder named after a module tests that module alone (links deform_<module>); any other
  # folder (cli, robustness) tests the whole tool: it links the pipeline and runs the deform executable.
  # A folder with a CMakeLists.txt of its own (tests/fuzz: libFuzzer targets, no Catch2) builds itself;
  # a folder without sources (tests/support: headers every test includes as "support/...") builds
  # nothing. Every test sees tests/ on its include path.
  file(GLOB _test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*)
  foreach(_dir ${_test_dirs})
    if(NOT IS_DIRECTORY ${_dir} OR EXISTS ${_dir}/CMakeLists.txt)
      continue()
    endif()
    get_filename_component(m ${_dir} NAME)
    file(GLOB _tsrc CONFIGURE_DEPENDS ${_dir}/*.cpp)
    if(_tsrc)
      add_executable(test_${m} ${_tsrc})
      # Every test folder sees tests/ (the shared support headers and the fixtures of other folders).
      target_include_directories(test_${m} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
      if(TARGET deform_${m})
        target_link_libraries(test_${m} PRIVATE deform_test_main deform_${m})
      else()
        target_link_libraries(test_${m} PRIVATE deform_test_main deform_farm deform_pipeline deform_diff)
        add_dependencies(test_${m} deform)
        target_compile_definitions(test_${m} PRIVATE DEFORM_EXE="$<TARGET_FILE:deform>" DEFORM_VERSION_STRING="${PROJECT_VERSION}")
      endif()
      add_test(NAME ${m} COMMAND test_${m} --order lex WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    endif()
  endforeach()
endif()

# The image tests read and write files with OpenImageIO directly, as the oracle of deform's own I/O.
foreach(_t test_raster test_diff)
  if(TARGET ${_t})
    target_link_libraries(${_t} PRIVATE OpenImageIO::OpenImageIO)
  endif()
endforeach()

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
  # slurm-submit with hostile job paths and options, through a fake sbatch (no Slurm needed).
  add_test(NAME farm_slurm_submit_paths COMMAND bash ${CMAKE_SOURCE_DIR}/tests/farm/slurm_submit_paths.sh $<TARGET_FILE:deform> ${CMAKE_SOURCE_DIR})
  set_tests_properties(farm_slurm_submit_paths PROPERTIES TIMEOUT 300)
endif()

if(DEFORM_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
