# lib/skeletal_job: a skeletal job (thesis chapter 2) from its loaded inputs to its frames: the shared
# precompute (harmonic fields), the method registry and its units (poisson, lbs, dqs, context).
deform_module(skeletal_job DEPS deform_core deform_mesh deform_skinning deform_rig deform_job deform_stage_cache deform_preview)
