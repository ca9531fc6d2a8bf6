deform_module(diff DEPS deform_core deform_mesh deform_raster deform_preview nlohmann_json::nlohmann_json)
