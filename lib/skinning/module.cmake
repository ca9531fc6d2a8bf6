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
