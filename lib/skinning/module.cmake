deform_module(skinning DEPS deform_core deform_mesh)
target_include_directories(deform_skinning PUBLIC ${SPECTRA_INCLUDE_DIR})
# CHOLMOD (libsuitesparse-dev, scripts/install_deps.sh) is a required dependency: the Poisson
# stitcher factors large meshes with its supernodal Cholesky (poisson_stitch_cholmod.cpp; the
# size threshold and its benchmark are in poisson_stitch.hpp). Debian puts cholmod.h in
# /usr/include/suitesparse.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(deform_skinning PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(deform_skinning PUBLIC ${CHOLMOD_LIBRARY} ${CMAKE_DL_LIBS})
# The context method's per-face kernel has a portable and an AVX2 build that must give the same
# bits (context_blend.hpp): no fused multiply-add, whatever the compiler's default. -Wno-psabi: the
# 4-double vectors only cross always-inline helpers, never a real call, so no ABI is involved.
set_source_files_properties(${CMAKE_SOURCE_DIR}/lib/skinning/context_blend.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
# The blend's two-face exponential must give the one-face route's bits (blended_face_rotation.hpp).
set_source_files_properties(${CMAKE_SOURCE_DIR}/lib/skinning/blended_face_rotation.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
