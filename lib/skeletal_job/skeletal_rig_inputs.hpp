#pragma once
// A skeletal job's inputs from a rig file (`"rig"`, issue 16): rest mesh, skeleton, handles and the
// animation's bone transforms, in place of rest + skeleton + handles + poses.
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <vector>

#include "job/job.hpp"
#include "skeletal_job/skeletal_inputs.hpp"

namespace deform {

/// Handle rule of rig jobs: vertex v is a handle vertex of bone b when b has the largest weight on v
/// (ties: the lowest bone) and that weight is at least `fraction` of b's largest weight on any vertex
/// (0.9: the vertices where the bone acts almost as much as anywhere). A rigidly skinned bone (peak
/// weight 1) so gets its vertices of weight >= 0.9, and a smoothly skinned one (animation_with_skeleton.fbx:
/// no bone above 0.73) the core of its region instead of nothing; a bone that is nowhere the largest
/// gets none. Other vertices are free (-1).
///
/// @param weights   #V by #B rows summing to 1
/// @param fraction  in (0, 1]
/// @return          #V bone index or -1
Eigen::VectorXi handles_from_weights(const Eigen::SparseMatrix<double, Eigen::RowMajor>& weights, double fraction);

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
/// handles_from_weights at 0.9 of each bone's peak), the rig, its animation and frame rate.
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
