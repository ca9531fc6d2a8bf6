// `deform validate` of a skeletal job (skeletal_kind.hpp): the precompute's own checks, the method's,
// and the conditioning of the system the method will factor.
#include <string>

#include "core/log.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "mesh/mesh_check.hpp"
#include "skeletal_job/skeletal_inputs.hpp"
#include "skeletal_job/skeletal_validate.hpp"
#include "skeletal_job/skeletal_methods.hpp"
#include "skeletal_job/skeletal_rig_checks.hpp"
#include "skinning/conditioning.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/mesh_components.hpp"
#include "skinning/poisson_pins.hpp"

namespace deform {
namespace {

/// The Dirichlet vertices of the system the method factors: every handle vertex for the influence
/// fields (eq. 2.1); for the Poisson stitch (eq. 2.3) the vertices the stitcher holds fixed, which
/// the pin mode decides (the whole root handle, or one of its vertices per component).
std::vector<int> system_dirichlet(SkeletalSystem system, const Job& job, const SkeletalInputs& in, int root) {
  if (system == SkeletalSystem::kInfluenceFields) return all_handle_vertices(in.handles);
  if (job.skeletal.pin == "all-handles") return all_handle_vertices(in.handles);  // every pin Dirichlet (2.7)
  const PinMode mode = job.skeletal.pin == "root-handle" ? PinMode::kRootHandle : PinMode::kTranslation;
  return poisson_fixed_vertices(vertex_components(in.rest.F, static_cast<int>(in.rest.V.rows())),
                                stitch_pins(in.rest.F, in.handles, root, !job.skeletal.rig.empty()).vertices, mode);
}

nlohmann::json conditioning_figures(SkeletalSystem system, const Job& job, const SkeletalInputs& in, int root,
                                    nlohmann::json& warnings) {
  const char* name = system == SkeletalSystem::kInfluenceFields ? "influence fields (eq. 2.1)"
                     : job.skeletal.pin == "all-handles" ? "Poisson stitch (eq. 2.3), every handle vertex pinned (2.7)"
                                                         : "Poisson stitch (eq. 2.3)";
  if (in.rest.V.rows() > kConditioningMaxVertices) {
    log_info("note: conditioning estimate skipped above " + std::to_string(kConditioningMaxVertices) + " vertices");
    return {{"system", name},
            {"skipped", "more than " + std::to_string(kConditioningMaxVertices) +
                            " vertices: the estimate would factor the whole system"}};
  }
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(in.rest);
  const Conditioning c = reduced_laplacian_conditioning(L, system_dirichlet(system, job, in, root));
  if (!(c.ratio < kConditionWarning))
    warnings.push_back(std::string("the ") + name + " system is ill-conditioned (ratio " + std::to_string(c.ratio) +
                       " above " + std::to_string(kConditionWarning) + "): look for near-degenerate triangles");
  return {{"system", name}, {"lambda_min", c.lambda_min}, {"lambda_max", c.lambda_max}, {"ratio", c.ratio},
          {"converged", c.converged}};
}

}  // namespace

nlohmann::json validate_skeletal(const Job& job, nlohmann::json& warnings) {
  const auto method = make_skeletal_method(job);
  const SkeletalInputs in = load_skeletal_inputs(job);
  const MeshReport mr = check_mesh(in.rest);
  nlohmann::json r;
  r["vertices"] = mr.vertices;
  r["faces"] = mr.faces;
  r["components"] = mr.components;
  r["boundary_loops"] = mr.boundary_loops;
  r["min_face_area"] = mr.min_face_area;
  r["bones"] = in.skeleton.bone_count();
  const int root = check_skeletal_rig(job, in);
  r["root_bone"] = root;
  method->validate(in, r);
  r["conditioning"] = conditioning_figures(method->system(), job, in, root, warnings);
  return r;
}

}  // namespace deform
