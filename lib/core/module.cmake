# lib/core: errors, cache blobs, hashing, frame specs, parallel loops; depends on no other module.
deform_module(core DEPS Eigen3::Eigen Threads::Threads)
target_compile_definitions(deform_core PUBLIC DEFORM_VERSION="${PROJECT_VERSION}")
