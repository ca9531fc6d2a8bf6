deform_module(raster DEPS deform_core OpenImageIO::OpenImageIO)
