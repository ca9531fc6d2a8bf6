#pragma once
// A skeletal job's inputs from a rig file (`"rig"`, issue 16): rest mesh, skeleton, handles and the
// animation's bone transforms, in place of rest + skeleton + handles + poses.
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <vector>

#include "job/job.hpp"
#include "skeletal_job/skeletal_inputs.hpp"

namespace deform {

/// Handle rule of rig jobs: vertex v is a handle vertex of bone b when b's weight on v is at least
/// `threshold` (0.9: the vertices a bone dominates almost alone); other vertices are free (-1).
///
/// @param weights    #V by #B rows summing to 1
/// @param threshold  in (0.5, 1]: at most one bone per vertex
/// @return           #V bone index or -1
Eigen::VectorXi handles_from_weights(const Eigen::SparseMatrix<double, Eigen::RowMajor>& weights, double threshold);

/// A connected component without any handle vertex (an eye, a tooth, a button) becomes a handle of
/// its dominant bone (the largest sum of weights over its vertices): it then moves rigidly with that
/// bone, where LBS of the asset weights puts a rigid part, and never drifts. The harmonic fields
/// need a handle in every component (eq. 2.1), so no component is refused.
///
/// @param F        #F by 3 triangles
/// @param weights  #V by #B asset weights
/// @param handles  in/out #V bone index or -1
/// @return         the number of components so attached
int attach_unhandled_components(const Eigen::MatrixXi& F, const Eigen::SparseMatrix<double, Eigen::RowMajor>& weights,
                                Eigen::VectorXi& handles);

/// Fill `in` from the job's rig file: rest, skeleton, handles (the job's selectors or DMAT, else
/// handles_from_weights at 0.9), the rig, its animation and frame rate.
///
/// @throws InputError / JobError naming the rig file: unreadable, no skinned mesh, unknown mesh or
///         animation (the message lists those that exist), non-finite keys, more than 1e6 frames
void load_rig_inputs(const Job& job, SkeletalInputs& in);

/// Frames of a rig job: 1..N, N = animation_frame_count at the job's rate.
std::vector<int> rig_job_frames(const SkeletalInputs& in);

/// The bone transforms of job frame `frame`: the animation at t = (frame - 1) / fps.
///
/// @throws InputError for a non-finite transform
std::vector<Eigen::Affine3d> rig_frame_transforms(const SkeletalInputs& in, int frame);

}  // namespace deform
