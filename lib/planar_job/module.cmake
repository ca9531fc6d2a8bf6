# lib/planar_job: a planar job (thesis chapters 3 and 4) from its cage and image to its frames: the
# inputs, the key interpolation, the method registry and its units, the per-frame map and warp.
deform_module(planar_job DEPS deform_core deform_mesh deform_planar deform_conformal deform_raster deform_job deform_stage_cache)
