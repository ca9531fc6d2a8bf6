# lib/preview: pictures of meshes (docs/DESIGN.md section 5, "Previews"): a deterministic software
# rasterizer, its camera, contact sheets. PNG and text go through lib/raster's image I/O plugin.
deform_module(preview DEPS deform_core deform_mesh deform_raster)
