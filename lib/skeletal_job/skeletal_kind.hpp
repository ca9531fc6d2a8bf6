#pragma once
// What the driver asks of a skeletal job (the table of job kinds, pipeline/job_kinds.cpp): its
// frames, its input files, its stages, its checks and its exports. Each answer that depends on the
// method comes from the method's unit (skeletal_method.hpp).
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// The frames the poses define. The method's fields are read (and typos refused) on the way.
/// @throws JobError / InputError if the poses or the method's fields cannot be read
std::vector<int> skeletal_job_frames(const Job& job);

/// The sequence file's layout: `fps`, else a rig job's file rate (else 24); a rig's per-corner texture
/// coordinates (3#F by 2, lib/rig's corner_uv), empty for other jobs and for rigs without any.
SequenceLayout skeletal_sequence_layout(const Job& job);

/// The first and last frame the poses define, without listing them.
std::pair<int, int> skeletal_frame_span(const Job& job);

/// Every input file besides the job file: rest mesh, skeleton, handles, poses, the method's own.
std::vector<std::string> skeletal_input_files(const Job& job);

/// Whether the job's method has an anchors stage.
bool skeletal_has_anchors_stage(const Job& job);

/// `deform export weights`: the harmonic influence fields (#V by #B) as DMAT (libigl's format).
void export_skeletal_weights(const Job& job, StageCache& cache, const ExportRequest& request);

/// `deform export rest`: the rest mesh the job deforms (a rig job's bind-pose mesh, merged and welded
/// as lib/rig documents), as OBJ or PLY by the path's extension.
void export_skeletal_rest(const Job& job, StageCache& cache, const ExportRequest& request);

/// `deform export anchors`: the anchors stage of the job's method, as JSON.
/// @throws JobError at /method if the method has no anchors stage
void export_skeletal_anchors(const Job& job, StageCache& cache, const ExportRequest& request);

/// `deform preview`: the rest mesh (a rig job's bind-pose mesh), which the camera frames.
PreviewScene skeletal_preview_scene(const Job& job);

/// `deform preview --colour-by influence:BONE`: bone BONE's harmonic influence field w_BONE (eq. 2.1),
/// from the precompute (the stage cache when it holds it).
/// @throws InputError naming --colour-by if BONE is not a bone index of the skeleton
Eigen::VectorXd skeletal_influence_values(const Job& job, StageCache& cache, const std::string& bone);

}  // namespace deform
