# lib/farm: what a render farm needs beyond one run: the task plan of a job and the merge of the
# per-chunk reports.
deform_module(farm DEPS deform_core deform_pipeline)
