# Each scripts/bench/bench_<name>.cpp builds one benchmark executable bench_<name>, linked against the
# whole library. Run them through scripts/bench/run.sh, which records docs/PERFORMANCE.md rows.
# bench_poisson_scale compares Eigen's SimplicialLDLT with CHOLMOD (libsuitesparse-dev, a required
# dependency of lib/skinning, whose module.cmake finds CHOLMOD_INCLUDE_DIR and CHOLMOD_LIBRARY; Eigen's
# CholmodSupport includes <cholmod.h>, which Debian ships in /usr/include/suitesparse).
file(GLOB _bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_src ${_bench_src})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  if(_name STREQUAL "bench_poisson_scale")
    target_include_directories(${_name} PRIVATE ${CHOLMOD_INCLUDE_DIR})
    target_link_libraries(${_name} PRIVATE ${CHOLMOD_LIBRARY})
  endif()
  target_link_libraries(${_name} PRIVATE deform_farm deform_pipeline deform_diff)
  if(_name STREQUAL "bench_rig")  # lib/rig directly
    target_link_libraries(${_name} PRIVATE deform_rig)
  endif()
  if(TARGET deform_conformal)  # bench_conformal drives lib/conformal directly
    target_link_libraries(${_name} PRIVATE deform_conformal)
  endif()
  target_compile_definitions(${_name} PRIVATE DEFORM_DATA="${DEFORM_DATA_DIR}")
endforeach()
# Optional baseline: CGAL's ARAP (Surface_mesh_deformation) when libcgal-dev is installed.
find_path(CGAL_SMD_INCLUDE CGAL/Surface_mesh_deformation.h)
if(CGAL_SMD_INCLUDE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/baseline_cgal_arap.cpp)
  add_executable(baseline_cgal_arap ${CMAKE_CURRENT_SOURCE_DIR}/baseline_cgal_arap.cpp)
  target_link_libraries(baseline_cgal_arap PRIVATE deform_mesh Eigen3::Eigen)
  target_compile_definitions(baseline_cgal_arap PRIVATE DEFORM_DATA="${DEFORM_DATA_DIR}")
endif()
