#pragma once
// Displacement pose-space deformation (Lewis, Cordner and Fong 2000, [LCF00]; thesis Fig. 2.5c), the
// baseline the context method is measured against on its own ground: every example is stored as a
// per-vertex displacement in the rest frame, the displacements are blended by pose-space weights and
// added to the rest shape before linear blend skinning. Here the weights are the context method's
// WPSD weights (wpsd.hpp), one element per vertex, so the two methods differ only in what they blend
// (vertex displacements under LBS against face gradients stitched by eq. 2.3).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "skinning/skeleton.hpp"
#include "skinning/sparse_weights.hpp"
#include "skinning/wpsd.hpp"

namespace deform {

/// The rest-frame displacement of one example: d(v) = M(v)^{-1} x(v) - rest(v), M(v) = sum_b w_b(v) T_b
/// the example pose's blended LBS transform at v. LBS of rest + d at the example's pose is then x
/// exactly (up to rounding): the interpolation property of PSD.
///
/// @param rest        #V by 3 rest positions
/// @param weights     #V rows of (bone, weight) (truncate_weights of the vertex fields)
/// @param transforms  #B absolute bone transforms of the example's pose
/// @param example     #V by 3 example positions
/// @param source      the example's file, for messages
/// @param where       appended to messages, e.g. " (job.json: /examples/0/mesh)"
/// @return            #V by 3 displacements
/// @throws InputError for a wrong vertex count, or a vertex whose blended transform is singular
///         (an LBS collapse at that pose: no rest-frame displacement reaches the example there)
Eigen::MatrixXd rest_frame_displacement(const Eigen::MatrixXd& rest, const SparseWeights& weights,
                                        const BoneTransforms& transforms, const Eigen::MatrixXd& example,
                                        const std::string& source, const std::string& where = {});

/// The per-vertex WPSD model of the examples: vertex v measures pose distance with the joint
/// influences of its own vertex fields (joint_influences of W's rows), as the context method's
/// anchors do with their face fields.
///
/// @param W            #V by #B vertex fields
/// @param bone_parent  #B parent bone or -1
/// @param poses        D by 3#B example rotation vectors (pose_row of each, radians)
/// @return             the model, one row per vertex
WpsdModel vertex_wpsd_model(const Eigen::MatrixXd& W, const Eigen::VectorXi& bone_parent, const Eigen::MatrixXd& poses);

/// Blend the examples' displacements: d(v) = sum_{j=1..D} a_j(v) d_j(v) (the rest pose, column 0 of
/// the weights, has no displacement).
///
/// @param weights        #V by D+1 WPSD weights (wpsd_weights)
/// @param displacements  D matrices #V by 3
/// @return               #V by 3
/// @throws InternalError for mismatched sizes (a bug in the caller)
Eigen::MatrixXd blend_displacements(const Eigen::MatrixXd& weights, const std::vector<Eigen::MatrixXd>& displacements);

/// One PSD frame: linear_blend_skinning(rest + d, weights, transforms). With d = 0 it is LBS of the
/// rest mesh exactly (the same operations).
///
/// @param rest          #V by 3
/// @param displacement  #V by 3 blended displacement
/// @param weights       #V rows of (bone, weight)
/// @param transforms    #B absolute bone transforms
/// @return              #V by 3
Eigen::MatrixXd pose_space_displacement(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& displacement,
                                        const SparseWeights& weights, const BoneTransforms& transforms);

}  // namespace deform
