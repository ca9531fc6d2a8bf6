#include "pipeline/gltf_output.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/output_pattern.hpp"
#include "core/version.hpp"
#include "gltf/corner_split.hpp"
#include "gltf/glb_sequence.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/obj_texcoords.hpp"
#include "pipeline/job_kinds.hpp"

namespace fs = std::filesystem;

namespace deform {
namespace {

/// A written frame mesh, read back as written (no checks: a deformed frame may have a degenerate
/// face that is still part of the sequence).
TriMesh read_frame_mesh(const Job& job, int frame) {
  const std::string file = expand_frame_pattern(job.output.mesh, frame);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(file, "frame " + std::to_string(frame) + "'s mesh is missing: run the frame first (" + job.file +
                               ": /output/mesh)");
  MeshReadOptions opt;
  opt.check = false;
  return read_mesh(file, opt);
}

}  // namespace

void write_job_gltf(const Job& job, const std::vector<int>& frames, FrameMeshes* computed, const std::string& path) {
  if (frames.empty()) throw InternalError("write_job_gltf", "no frame to write");
  std::vector<Eigen::MatrixXd> V;
  V.reserve(frames.size());
  Eigen::MatrixXi F;
  bool have_faces = false;
  if (computed && !computed->frames().empty()) {  // before the frames are taken
    F = computed->faces();
    have_faces = true;
  }
  std::string first_file;  // the first frame read back, for its texture coordinates
  for (int f : frames) {
    Eigen::MatrixXd kept;
    if (computed && computed->take(f, kept)) {
      V.push_back(std::move(kept));
      continue;
    }
    TriMesh m = read_frame_mesh(job, f);
    if (!have_faces) {
      F = m.F;
      have_faces = true;
    }
    if (m.F.rows() != F.rows() || m.F != F || (!V.empty() && m.V.rows() != V.front().rows()))
      throw InputError(expand_frame_pattern(job.output.mesh, f),
                       "frame " + std::to_string(f) + " has another topology than frame " + std::to_string(frames[0]) +
                           ": a .glb sequence needs the same vertices and faces in every frame");
    if (first_file.empty()) first_file = expand_frame_pattern(job.output.mesh, f);
    V.push_back(std::move(m.V));
  }
  Eigen::MatrixXd uv;
  const Eigen::MatrixXd* UV = computed ? computed->uv() : nullptr;
  if (!UV && !first_file.empty() && fs::path(first_file).extension() == ".obj") {
    uv = read_obj_texcoords(first_file);
    if (uv.rows() == V.front().rows() && uv.rows() > 0) UV = &uv;
  }
  const SequenceLayout layout = job_kind(job).sequence_layout(job);
  const double fps = layout.fps;
  const std::string generator = std::string("deform ") + version();
  const Eigen::MatrixXd& corner = layout.corner_uv;
  if (!UV && corner.rows() > 0 && corner.rows() == 3 * F.rows()) {
    // A rig's texture coordinates are per corner: a render vertex per (vertex, coordinate) pair.
    const CornerSplit split = split_corners_by_uv(F, corner);
    for (Eigen::MatrixXd& frame : V) frame = gather_rows(frame, split.source);
    return write_glb_sequence(path, split.F, V, frames, fps, &split.uv, generator);
  }
  write_glb_sequence(path, F, V, frames, fps, UV, generator);
}

}  // namespace deform
