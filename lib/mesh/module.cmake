deform_module(mesh DEPS deform_core OpenMeshCore OpenMeshTools)
