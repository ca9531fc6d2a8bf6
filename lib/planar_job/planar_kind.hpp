#pragma once
// What the driver asks of a planar job (the table of job kinds, pipeline/job_kinds.cpp): its frames,
// its input files and its exports. What depends on the method comes from its unit (planar_method.hpp).
#include <string>
#include <utility>
#include <vector>

#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// Every frame from the first key to the last. The method's fields are read (and typos refused).
/// @throws JobError at a bad method field
std::vector<int> planar_job_frames(const Job& job);

/// The sequence file's layout: the job's `fps` (default 24); no corner coordinates (a planar frame's
/// are per vertex, in its OBJ and its kept meshes).
SequenceLayout planar_sequence_layout(const Job& job);

/// The first and last key frame.
std::pair<int, int> planar_frame_span(const Job& job);

/// Every input file besides the job file: image, mesh, cage OBJ.
std::vector<std::string> planar_input_files(const Job& job);

/// No planar method has an anchors stage.
bool planar_has_anchors_stage(const Job& job);

/// `deform export coords`: one coordinate function of the job's method over the cage interior as EXR
/// (re, im, abs + preview): k_j for cauchy-green, the Szegő-corrected sum_k C_k M_kj for szego, the
/// P2P function of control point j for p2p, the MLS coordinate of control j for mls.
/// @throws JobError for a function index the method does not have
void export_planar_coords(const Job& job, StageCache& cache, const ExportRequest& request);

/// Whether `export coords` writes pictures into a folder: -o not ending in .exr (planar_pictures.hpp).
bool planar_coords_writes_folder(const ExportRequest& request);

/// `deform validate` of a planar job: cage (orientation), method checks, image and output sizes.
/// @param warnings  receives warnings (strings)
nlohmann::json validate_planar(const Job& job, nlohmann::json& warnings);

/// `deform preview`: the cage's vertices (z = 0, picture coordinates: +y down), whose box the camera
/// frames, and the source image the frames' texture coordinates index.
PreviewScene planar_preview_scene(const Job& job);

/// `deform preview`: the rest triangulation the frame meshes map, the shape points and faces of the
/// precompute stage (planar_coordinates_stage.hpp; a cache hit after `deform run`, else computed and
/// cached as `run` would).
/// @throws JobError / InputError as loading the job's inputs does
PlanarPreviewRest planar_preview_rest(const Job& job, StageCache& cache);

}  // namespace deform
