deform_module(planar DEPS deform_core ISOLATE triangulate_cage.cpp ISOLATE_DEPS CGAL::CGAL)
