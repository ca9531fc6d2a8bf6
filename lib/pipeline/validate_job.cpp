#include "pipeline/validate_job.hpp"

#include "core/log.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "mesh/mesh_check.hpp"
#include "pipeline/planar_inputs.hpp"
#include "pipeline/prepared_job.hpp"
#include "pipeline/job_checks.hpp"
#include "pipeline/run_job.hpp"
#include "pipeline/skeletal_anchors.hpp"
#include "pipeline/skeletal_inputs.hpp"
#include "skinning/conditioning.hpp"
#include "skinning/influence_fields.hpp"

namespace deform {

nlohmann::json validate_job(const Job& job) {
  nlohmann::json r;
  nlohmann::json warnings = nlohmann::json::array();
  r["kind"] = job.kind;
  const std::vector<int> frames = resolve_frames(job, RunOptions{});
  // The checks run makes before its first frame, so that exit 0 here means run will not refuse.
  check_job_outputs(job, frames, report_path(job, RunOptions{}, frames));
  r["frames"] = frames.size();
  if (!frames.empty()) r["frame_range"] = {frames.front(), frames.back()};
  if (job.kind == "skeletal") {
    const SkeletalInputs in = load_skeletal_inputs(job);
    const MeshReport mr = check_mesh(in.rest);
    r["vertices"] = mr.vertices;
    r["faces"] = mr.faces;
    r["components"] = mr.components;
    r["boundary_loops"] = mr.boundary_loops;
    r["min_face_area"] = mr.min_face_area;
    r["bones"] = in.skeleton.bone_count();
    const int root = check_skeletal_rig(job, in);
    r["root_bone"] = root;
    // The examples as the anchors stage reads them, so that a bad example fails here and not in run.
    if (job.skeletal.method == "context") r["examples"] = check_context_examples(job, in);
    // Conditioning of the stitching system with the root handle as its Dirichlet set (Spectra).
    if (in.rest.V.rows() > kConditioningMaxVertices) {
      r["conditioning"] = {{"skipped", "more than " + std::to_string(kConditioningMaxVertices) +
                                           " vertices: the estimate would factor the whole system"}};
      log_info("note: conditioning estimate skipped above " + std::to_string(kConditioningMaxVertices) + " vertices");
    } else {
      const Eigen::SparseMatrix<double> L = cotangent_laplacian(in.rest);
      const Conditioning c = reduced_laplacian_conditioning(L, handle_vertices(in.handles, root));
      r["conditioning"] = {{"lambda_min", c.lambda_min}, {"lambda_max", c.lambda_max}, {"ratio", c.ratio},
                           {"converged", c.converged}};
      if (!(c.ratio < kConditionWarning))
        warnings.push_back("the stitching system is ill-conditioned (ratio " + std::to_string(c.ratio) +
                           " above " + std::to_string(kConditionWarning) + "): look for near-degenerate triangles");
    }
  } else {
    const PlanarInputs in = load_planar_inputs(job);
    r["cage_vertices"] = in.cage.z.size();
    r["cage_was_clockwise"] = in.cage.was_clockwise;
    if (in.cage.was_clockwise) warnings.push_back("the cage is clockwise; it is used reversed (counter-clockwise)");
    if (in.image) r["image_size"] = {in.image->width, in.image->height};
    r["output_size"] = {in.out_width, in.out_height};
  }
  r["warnings"] = warnings;
  return r;
}

}  // namespace deform
