deform_module(skinning DEPS deform_core deform_mesh)
target_include_directories(deform_skinning PUBLIC ${SPECTRA_INCLUDE_DIR})
