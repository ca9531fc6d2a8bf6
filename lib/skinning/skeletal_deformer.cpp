#include "skinning/skeletal_deformer.hpp"

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/bone_stretch.hpp"
#include "skinning/rotation_blend.hpp"

namespace deform {
namespace {
int pick_root(const Skeleton& s, const Eigen::VectorXi& handles, int requested, const std::string& source) {
  if (requested < 0) return default_root_bone(s.bone_parent, handles);
  if (requested >= s.bone_count())
    throw InputError(source, "root bone " + std::to_string(requested) + " does not exist; the skeleton has " +
                                 std::to_string(s.bone_count()) + " bones");
  if (!(handles.array() == requested).any())
    throw InputError(source, "root bone " + std::to_string(requested) + " has no handle vertex to pin");
  return requested;
}
InfluenceFields cached_fields(const Skeleton& s, const Eigen::VectorXi& handles, const Eigen::MatrixXd& W) {
  InfluenceFields f;
  f.W = W;
  for (int b = 0; b < s.bone_count(); ++b)
    if (!(handles.array() == b).any()) f.bones_without_handle.push_back(b);
  f.min_value = W.size() ? W.minCoeff() : 0;
  f.max_value = W.size() ? W.maxCoeff() : 0;
  return f;
}
/// `fields`, after checking that W fits the mesh and skeleton.
std::shared_ptr<const InfluenceFields> checked(std::shared_ptr<const InfluenceFields> fields, const TriMesh& rest,
                                               const Skeleton& s, const std::string& source) {
  const Eigen::MatrixXd& W = fields->W;
  if (W.rows() != rest.V.rows() || W.cols() != s.bone_count())
    throw InputError(source, "cached influence fields are " + std::to_string(W.rows()) + " by " +
                                 std::to_string(W.cols()) + "; the rig needs " + std::to_string(rest.V.rows()) +
                                 " by " + std::to_string(s.bone_count()));
  return fields;
}
}  // namespace

StitchPins rig_stitch_pins(const Eigen::MatrixXi& F, const Eigen::VectorXi& handles, int root,
                           const SkinningOptions& options) {
  if (options.all_handles) return all_handle_pins(handles);
  return stitch_pins(F, handles, root, options.part_pins);
}

PinMode rig_pin_mode(const SkinningOptions& options) {
  // Positional constraints (thesis 2.7) are Dirichlet vertices: a translation fit would move them.
  return options.all_handles ? PinMode::kRootHandle : options.pin;
}

SkeletalDeformer::SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                                   const Eigen::MatrixXd& W, const SkinningOptions& options, const std::string& source)
    : SkeletalDeformer(rest, skeleton, handles, std::make_shared<const InfluenceFields>(cached_fields(skeleton, handles, W)),
                       options, source) {}

SkeletalDeformer::SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                                   std::shared_ptr<const InfluenceFields> fields, const SkinningOptions& options,
                                   const std::string& source)
    : rest_(rest),
      skeleton_(skeleton),
      fields_(checked(std::move(fields), rest, skeleton, source)),
      face_weights_(face_fields(rest.F, fields_->W, options.cutoff)),
      root_bone_(pick_root(skeleton, handles, options.root_bone, source)),
      per_pin_bones_(options.part_pins || options.all_handles),
      pins_(rig_stitch_pins(rest.F, handles, root_bone_, options)),
      stitcher_(rest, cotangent_laplacian(rest, source), pins_.vertices, rig_pin_mode(options), source,
                options.backend) {}

SkeletalDeformer::SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                                   std::shared_ptr<const InfluenceFields> fields, PoissonFactorView factor,
                                   const SkinningOptions& options, const std::string& source)
    : rest_(rest),
      skeleton_(skeleton),
      fields_(checked(std::move(fields), rest, skeleton, source)),
      face_weights_(face_fields(rest.F, fields_->W, options.cutoff)),
      root_bone_(pick_root(skeleton, handles, options.root_bone, source)),
      per_pin_bones_(options.part_pins || options.all_handles),
      pins_(rig_stitch_pins(rest.F, handles, root_bone_, options)),
      stitcher_(rest, std::move(factor), pins_.vertices, rig_pin_mode(options), source) {}

SkeletalDeformer::SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                                   const SkinningOptions& options, const std::string& source)
    : SkeletalDeformer(rest, skeleton, handles, cotangent_laplacian(rest, source), options, source) {}

SkeletalDeformer::SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                                   const Eigen::SparseMatrix<double>& L, const SkinningOptions& options,
                                   const std::string& source)
    : rest_(rest),
      skeleton_(skeleton),
      fields_(std::make_shared<const InfluenceFields>(influence_fields(rest, L, handles, skeleton.bone_count(), source))),
      face_weights_(face_fields(rest.F, fields_->W, options.cutoff)),
      root_bone_(pick_root(skeleton, handles, options.root_bone, source)),
      per_pin_bones_(options.part_pins || options.all_handles),
      pins_(rig_stitch_pins(rest.F, handles, root_bone_, options)),
      stitcher_(rest, L, pins_.vertices, rig_pin_mode(options), source, options.backend) {}

std::vector<Eigen::Matrix3d> SkeletalDeformer::face_rotations(const BoneTransforms& transforms,
                                                              const std::vector<Eigen::Vector3d>* unwrapped) const {
  if (static_cast<int>(transforms.size()) != skeleton_.bone_count())
    throw InternalError("SkeletalDeformer::face_rotations", "the pose has " + std::to_string(transforms.size()) +
                                                                " transforms; the skeleton has " +
                                                                std::to_string(skeleton_.bone_count()) + " bones");
  return blend_rotations(face_weights_, bone_rotations(transforms), unwrapped);
}

std::vector<Eigen::Matrix3d> SkeletalDeformer::face_transforms(const BoneTransforms& transforms,
                                                               const std::vector<Eigen::Vector3d>* unwrapped) const {
  std::vector<Eigen::Matrix3d> M = face_rotations(transforms, unwrapped);
  const BoneStretches stretches = bone_stretches(transforms);
  if (stretches.rigid()) return M;
  const std::vector<Eigen::Matrix3d> S = blend_stretches(face_weights_, stretches);
  for (size_t f = 0; f < M.size(); ++f) M[f] = M[f] * S[f];
  return M;
}

Eigen::MatrixXd SkeletalDeformer::pin_targets(const BoneTransforms& transforms) const {
  // Without part pins every pin follows the root: the thesis's targets, in their operation order.
  if (!per_pin_bones_) return stitcher_.rigid_pin_targets(transforms.at(root_bone_));
  Eigen::MatrixXd T(pins_.vertices.size(), 3);
  for (size_t k = 0; k < pins_.vertices.size(); ++k)
    T.row(static_cast<Eigen::Index>(k)) =
        (transforms.at(static_cast<size_t>(pins_.bones[k])) * Eigen::Vector3d(rest_.V.row(pins_.vertices[k]))).transpose();
  return T;
}

Eigen::MatrixXd SkeletalDeformer::stitch(const std::vector<Eigen::Matrix3d>& S, const BoneTransforms& transforms,
                                         PoissonStats* stats) const {
  return stitcher_.solve(S, pin_targets(transforms), stats);
}

Eigen::MatrixXd SkeletalDeformer::stitch_corner_terms(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& terms,
                                                      const BoneTransforms& transforms, PoissonStats* stats) const {
  return stitcher_.solve_corner_terms(terms, pin_targets(transforms), stats);
}

Eigen::MatrixXd SkeletalDeformer::pose(const BoneTransforms& transforms, PoissonStats* stats,
                                       const std::vector<Eigen::Vector3d>* unwrapped) const {
  return stitch(face_transforms(transforms, unwrapped), transforms, stats);
}

Eigen::MatrixXd SkeletalDeformer::linear_blend(const BoneTransforms& transforms) const {
  return linear_blend_skinning(rest_.V, truncate_weights(fields_->W, 1.0), transforms);
}

Eigen::MatrixXd SkeletalDeformer::dual_quaternion(const BoneTransforms& transforms) const {
  const Eigen::MatrixXd pivots = bone_pivots(skeleton_);
  return dual_quaternion_skinning(rest_.V, truncate_weights(fields_->W, 1.0), transforms, &pivots);
}

}  // namespace deform
