#pragma once
// The whole skeletal pipeline of thesis section 2.3.2 behind one object: precompute once per rest
// mesh (Laplacian, harmonic fields, truncation, Poisson factor), then pose per frame. The fields and
// the factor can come from a cache instead (the pipeline's stage cache).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mesh/tri_mesh.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/poisson_pins.hpp"
#include "skinning/poisson_stitch.hpp"
#include "skinning/skeleton.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// Precompute parameters.
struct SkinningOptions {
  double cutoff = 0.95;               ///< face-field truncation (section 2.5); 1.0 disables
  /// Translation, a job's default (`pin` in the job file); kRootHandle pins the root handle
  /// rigidly, as the thesis does.
  PinMode pin = PinMode::kTranslation;
  int root_bone = -1;                 ///< bone whose handle is pinned; -1 = default_root_bone
  /// Pin each connected component without a root-handle vertex by its dominant bone's handle
  /// (stitch_pins, poisson_pins.hpp): rig jobs, whose characters are several meshes and parts.
  /// Off: every component must hold a root-handle vertex (the thesis's rule).
  bool part_pins = false;
  /// Pin every handle vertex by its own bone as a Dirichlet vertex (`pin: all-handles`, thesis 2.7;
  /// all_handle_pins): the stitcher then holds all pins fixed whatever `pin` says, and part_pins
  /// has nothing left to do.
  bool all_handles = false;
  /// Who factors the Poisson system: by size (no job field; tests force a backend).
  PoissonBackend backend = PoissonBackend::kBySize;
};

/// The pins a rig with these options stitches with: all_handle_pins with options.all_handles, else
/// stitch_pins (the root handle, and with part_pins each part's dominant bone).
///
/// @param F        #F by 3 faces
/// @param handles  #V bone index or -1
/// @param root     the root bone
/// @param options  SkinningOptions (all_handles, part_pins)
/// @return         the pins and their bones
StitchPins rig_stitch_pins(const Eigen::MatrixXi& F, const Eigen::VectorXi& handles, int root,
                           const SkinningOptions& options);

/// The stitcher's pin mode under these options: kRootHandle (every pin Dirichlet) with all_handles.
PinMode rig_pin_mode(const SkinningOptions& options);

/// Precomputed rig: build once, pose many frames (const, thread-safe to call concurrently).
class SkeletalDeformer {
 public:
  /// @param rest      rest mesh, #V by 3, #F by 3
  /// @param skeleton  #B bones (make_skeleton)
  /// @param handles   #V bone indices, -1 free
  /// @param options   SkinningOptions
  /// @param source    name used in error messages (e.g. the job file), may be empty
  /// @throws InputError for degenerate faces, bad handles, a component without handle/pin, a root
  ///         bone without a handle
  SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                   const SkinningOptions& options = {}, const std::string& source = {});

  /// Same, with vertex fields loaded from a precompute cache instead of solved (eq. 2.1 skipped).
  ///
  /// @param W  #V by #B vertex fields (fields().W of an earlier rig of the same inputs)
  /// @throws InputError if W's size does not match the mesh and skeleton
  SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                   const Eigen::MatrixXd& W, const SkinningOptions& options = {}, const std::string& source = {});

  /// Same, sharing fields computed or loaded by the caller (no copy of W).
  ///
  /// @param fields  fields.W #V by #B vertex fields, kept alive by the rig
  /// @throws InputError if W's size does not match the mesh and skeleton
  SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                   std::shared_ptr<const InfluenceFields> fields, const SkinningOptions& options = {},
                   const std::string& source = {});

  /// Same, with the Poisson factor of an earlier rig of the same inputs (the stage cache's, used in
  /// place): no Laplacian and no factorization.
  ///
  /// @param fields  as above
  /// @param factor  stitcher().factor() of a rig with the same mesh, pins (root bone's handle) and
  ///                pin mode, or views into its cache entry (with part pins: the same pins())
  /// @throws InputError as above
  /// @throws RuntimeFailure if `factor` does not fit (PoissonStitcher)
  SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                   std::shared_ptr<const InfluenceFields> fields, PoissonFactorView factor,
                   const SkinningOptions& options = {}, const std::string& source = {});

  /// Per-face blended rotations R(f) of a pose (section 2.3.2), the S of eq. 2.3 without examples.
  ///
  /// @param transforms  #B absolute bone transforms (forward_kinematics)
  /// @param unwrapped   optional #B branch hints for turns beyond 180 deg (unwrapped_rotation_vectors)
  /// @return            #F rotations
  std::vector<Eigen::Matrix3d> face_rotations(const BoneTransforms& transforms,
                                              const std::vector<Eigen::Vector3d>* unwrapped = nullptr) const;

  /// Per-face transforms R(f) S(f) of a pose: face_rotations times the bones' polar stretches
  /// blended in log space with the same face weights (bone_stretch.hpp). Exactly face_rotations
  /// when every bone is rigid.
  ///
  /// @param transforms  #B absolute bone transforms (rotation, translation, scale)
  /// @param unwrapped   optional #B branch hints, as face_rotations
  /// @return            #F 3x3
  /// @throws InputError for a mirroring or collapsing bone transform
  std::vector<Eigen::Matrix3d> face_transforms(const BoneTransforms& transforms,
                                               const std::vector<Eigen::Vector3d>* unwrapped = nullptr) const;

  /// Poisson-stitched pose: blend (face_transforms), divergence, back-substitute (eq. 2.3), pins
  /// following the root bone's transform (its translation and scale included); with part pins each
  /// part's pins follow their own bone's (pins()).
  ///
  /// @param transforms  #B absolute bone transforms
  /// @param stats       out (optional): relative residual
  /// @param unwrapped   optional #B branch hints (rotation-vector poses), see blend_rotations
  /// @return            #V by 3
  Eigen::MatrixXd pose(const BoneTransforms& transforms, PoissonStats* stats = nullptr,
                       const std::vector<Eigen::Vector3d>* unwrapped = nullptr) const;

  /// Poisson stitching of arbitrary per-face gradients (examples: R(f) A_f), same pins.
  ///
  /// @param S           #F 3x3 deformation gradients
  /// @param transforms  #B absolute bone transforms (the root bone's moves the pins; with part pins
  ///                    each pin's bone)
  /// @param stats       out (optional)
  /// @return            #V by 3
  Eigen::MatrixXd stitch(const std::vector<Eigen::Matrix3d>& S, const BoneTransforms& transforms,
                         PoissonStats* stats = nullptr) const;

  /// Poisson stitching from the divergence's corner terms (PoissonStitcher::solve_corner_terms), same pins.
  ///
  /// @param terms       3#F by 3: row 3f+c = S_f stitcher().corner_gradients()[3f+c]
  /// @param transforms  #B absolute bone transforms
  /// @param stats       out (optional)
  /// @return            #V by 3
  Eigen::MatrixXd stitch_corner_terms(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& terms,
                                      const BoneTransforms& transforms, PoissonStats* stats = nullptr) const;

  /// Baselines with the same harmonic (untruncated) vertex weights, truncated per call: the Poisson
  /// rig never needs them, and a farm task should not pay for them (the pipeline's LBS and DQS
  /// methods keep their own).
  Eigen::MatrixXd linear_blend(const BoneTransforms& transforms) const;
  Eigen::MatrixXd dual_quaternion(const BoneTransforms& transforms) const;

  const TriMesh& rest() const { return rest_; }
  const Skeleton& skeleton() const { return skeleton_; }
  const InfluenceFields& fields() const { return *fields_; }  ///< W: #V by #B, bones without handle
  const SparseWeights& face_weights() const { return face_weights_; }
  const PoissonStitcher& stitcher() const { return stitcher_; }
  int root_bone() const { return root_bone_; }
  /// The stitch's pins and the bone each follows (fixed at construction, only their targets move).
  const StitchPins& pins() const { return pins_; }
  /// Where the pins go in a pose: each pin's bone transform applied to its rest position.
  ///
  /// @param transforms  #B absolute bone transforms
  /// @return            #P by 3, in pins().vertices order
  Eigen::MatrixXd pin_targets(const BoneTransforms& transforms) const;

 private:
  TriMesh rest_;
  Skeleton skeleton_;
  std::shared_ptr<const InfluenceFields> fields_;  // shared with the pipeline's precompute
  SparseWeights face_weights_;
  int root_bone_;
  bool per_pin_bones_;  // part or all-handle pins: each pin follows its own bone
  StitchPins pins_;  // before stitcher_, which is built from pins_.vertices
  PoissonStitcher stitcher_;

  /// The field-solving constructor's body, with the Laplacian computed once for fields and stitcher.
  SkeletalDeformer(const TriMesh& rest, const Skeleton& skeleton, const Eigen::VectorXi& handles,
                   const Eigen::SparseMatrix<double>& L, const SkinningOptions& options, const std::string& source);
};

}  // namespace deform
