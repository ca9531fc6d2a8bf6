#include "mesh/dmat_io.hpp"
#include "pipeline/planar_method.hpp"
#include "pipeline/prepared_job.hpp"
#include "pipeline/skeletal_inputs.hpp"
#include "skinning/skeleton.hpp"

namespace deform {

std::vector<int> job_frames(const Job& job) {
  if (job.kind == "skeletal") {
    const Skeleton skeleton = load_skeleton(job);
    const Eigen::MatrixXd rows = job.skeletal.pose_dmat.empty() ? Eigen::MatrixXd() : read_dmat(job.skeletal.pose_dmat);
    return skeletal_frames(job, skeleton, rows);
  }
  make_planar_method(job);  // its fields are read (and typos refused) even when only frames are listed
  std::vector<int> frames;
  for (int f = job.planar.keys.front().frame; f <= job.planar.keys.back().frame; ++f) frames.push_back(f);
  return frames;
}

std::pair<int, int> job_frame_span(const Job& job) {
  if (job.kind == "skeletal") {
    const SkeletalJob& s = job.skeletal;
    if (s.pose_dmat.empty()) return {s.keys.front().frame, s.keys.back().frame};
    const Skeleton skeleton = load_skeleton(job);
    const int count = s.pose_ramp > 0 ? s.pose_ramp : pose_frame_count(read_dmat(s.pose_dmat), skeleton.bone_count(), s.pose_dmat);
    return {s.first_frame, s.first_frame + count - 1};
  }
  return {job.planar.keys.front().frame, job.planar.keys.back().frame};
}

}  // namespace deform
