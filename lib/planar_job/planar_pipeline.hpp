#pragma once
// The planar pipeline (thesis chapters 3 and 4): the job's method (planar_method.hpp, whichever it is)
// precomputes the coordinate matrix K of the shape's points, cached (planar_coordinates_stage.hpp);
// per frame it maps its key to coefficients c and one complex matrix-vector product K c maps every
// point, then the image is warped and written (planar_frame.hpp).
#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// Run the precompute of a planar job (planar jobs have no anchors stage), using the cache.
/// @return  the precompute's figures and, for Stage::kSolve, the frame solve
/// @throws JobError / InputError for bad inputs
PreparedJob prepare_planar(const Job& job, StageCache& cache, Stage last);

}  // namespace deform
