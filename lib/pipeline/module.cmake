# lib/pipeline: the thin driver (run, validate, export) that reaches the two job families through the
# table of job kinds (job_kinds.hpp).
deform_module(pipeline DEPS deform_core deform_job deform_stage_cache deform_skeletal_job deform_planar_job deform_gltf deform_preview)
