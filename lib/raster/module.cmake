# OpenImageIO is not linked: it is the image I/O plugin's (image_io_plugin.hpp), opened with dlopen.
deform_module(raster DEPS deform_core Imath::Imath ${CMAKE_DL_LIBS})
add_dependencies(deform_raster deform_image_io)
target_compile_definitions(deform_raster PRIVATE DEFORM_IMAGE_IO_BUILD_PATH="$<TARGET_FILE:deform_image_io>")
