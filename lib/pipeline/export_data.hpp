#pragma once
// `deform export`: precomputed data for other tools, whatever each job kind offers (job_kinds.hpp):
// skeletal jobs their influence fields (DMAT) and anchors (JSON), planar jobs a coordinate function
// (EXR); for every kind, `gltf`: the written frame meshes as one .glb (gltf_output.hpp).
#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// Write what `request.what` names for the job.
/// @throws JobError at /kind if the job's kind has no such data (naming what it has)
void export_job_data(const Job& job, StageCache& cache, const ExportRequest& request);

}  // namespace deform
