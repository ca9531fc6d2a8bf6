#pragma once
// output.gltf: the frames of a run, or of a job's written frames, as one .glb (gltf/glb_sequence.hpp).
#include <string>
#include <vector>

#include "job/job.hpp"
#include "stage_cache/frame_meshes.hpp"

namespace deform {

/// Write the .glb of `frames`: each frame's mesh from `computed` if it holds the frame, else read back
/// from the frame's written mesh file (output.mesh: a resumed run's skipped frames, the chunks of a
/// farm run). Texture coordinates from `computed`, else from the first OBJ's `vt` records (planar
/// jobs). Animation times (n - frames[0]) / fps, fps the kind's sequence_fps (job_kinds.hpp).
///
/// @param job       the job (output.mesh, fps)
/// @param frames    frame numbers, increasing, at least one
/// @param computed  meshes kept by this run, or nullptr; the frames used are moved out of it
/// @param path      the .glb to write (atomically)
/// @throws InputError naming the file for a frame mesh that is missing, unreadable or of another
///         topology than the first frame's; RuntimeFailure if the file cannot be written
void write_job_gltf(const Job& job, const std::vector<int>& frames, FrameMeshes* computed, const std::string& path);

}  // namespace deform
