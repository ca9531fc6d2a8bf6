// The ways of fixing the stitching's free translation (job field "pin"), measured on the human
// (issue 4; `all-handles`, thesis 2.7, issue 19): how well each reproduces the examples from their
// own exact gradients (the context method's defining property), how far apart the modes put the
// skinned 394-frame sequence, and what each costs per frame, the modes run one after the other in
// the same process on the same frames. Prints markdown rows.
//
//   bench_pin_modes [--frames N]
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/tgf_io.hpp"
#include "skinning/deformation_gradient.hpp"
#include "skinning/handles.hpp"
#include "skinning/skeletal_deformer.hpp"

using namespace deform;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  int frames = 394;
  for (int a = 1; a + 1 < argc; ++a)
    if (!std::strcmp(argv[a], "--frames")) frames = std::atoi(argv[a + 1]);
  const std::string dir = DEFORM_DATA "/skinning/context-aware/";
  const TriMesh rest = read_mesh(dir + "rest.obj");
  const Skeleton skel = make_skeleton(read_tgf(dir + "skeleton.tgf"), dir + "skeleton.tgf");
  const Eigen::VectorXi handles =
      handles_from_values(read_dmat(dir + "handles.dmat"), static_cast<int>(rest.V.rows()), skel.bone_count());
  const double diag = (rest.V.colwise().maxCoeff() - rest.V.colwise().minCoeff()).norm();
  const Eigen::MatrixXd poses = read_dmat(dir + "pose.dmat");
  frames = std::min(frames, pose_frame_count(poses, skel.bone_count()));

  std::printf("| pin | measurement | value | notes |\n|---|---|---|---|\n");
  std::vector<Eigen::MatrixXd> sequence[3];
  double per_frame[3] = {0, 0, 0};
  for (int m = 0; m < 3; ++m) {
    SkinningOptions opt;
    opt.pin = m == 1 ? PinMode::kTranslation : PinMode::kRootHandle;
    opt.all_handles = m == 2;
    const char* name = m == 0 ? "root-handle" : m == 1 ? "translation" : "all-handles";
    const SkeletalDeformer rig(rest, skel, handles, opt);
    double worst = 0, worst_detrended = 0;
    for (int e = 0; e < 4; ++e) {
      const std::string eg = dir + "eg" + std::to_string(e);
      const TriMesh example = read_mesh(eg + ".obj");
      const BoneTransforms T = forward_kinematics(skel, pose_frame(read_dmat(eg + ".dmat"), skel.bone_count(), 0));
      const Eigen::MatrixXd X = rig.stitch(deformation_gradients(rest.V, example.V, rest.F), T);
      const Eigen::MatrixXd D = X - example.V;
      worst = std::max(worst, D.rowwise().norm().maxCoeff() / diag);
      const Eigen::RowVector3d shift = D.colwise().mean();
      worst_detrended = std::max(worst_detrended, (D.rowwise() - shift).rowwise().norm().maxCoeff() / diag);
    }
    std::printf("| %s | examples eg0..eg3 from their exact gradients: max error / bbox diagonal | %.3g | %.3g after removing the mean translation |\n",
                name, worst, worst_detrended);
    std::vector<double> ms;
    for (int f = 0; f < frames; ++f) {
      const BoneTransforms T = forward_kinematics(skel, pose_frame(poses, skel.bone_count(), f));
      const auto t0 = std::chrono::steady_clock::now();
      sequence[m].push_back(rig.pose(T));
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    per_frame[m] = median(ms);
    std::printf("| %s | per frame (blend + RHS + back-substitution), 1 thread | %.2f ms | median of %d frames; factor %ld nonzeros, %zu pins |\n",
                name, per_frame[m], frames, rig.stitcher().factor_nonzeros(), rig.pins().vertices.size());
  }
  double apart = 0;
  for (int f = 0; f < frames; ++f)
    apart = std::max(apart, (sequence[0][f] - sequence[1][f]).rowwise().norm().maxCoeff() / diag);
  std::printf("| both | skinned sequence, root-handle vs translation: max distance / bbox diagonal | %.3g | over %d frames |\n",
              apart, frames);
  apart = 0;
  for (int f = 0; f < frames; ++f)
    apart = std::max(apart, (sequence[2][f] - sequence[1][f]).rowwise().norm().maxCoeff() / diag);
  std::printf("| both | skinned sequence, all-handles vs translation: max distance / bbox diagonal | %.3g | over %d frames |\n",
              apart, frames);
  std::printf("| all-handles | per frame over translation | %.3f | ratio of the medians above, same run |\n",
              per_frame[2] / per_frame[1]);
  return 0;
}
