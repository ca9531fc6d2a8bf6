#include "stage_cache/frame_meshes.hpp"

namespace deform {

void FrameMeshes::add(int frame, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd* UV) {
  std::lock_guard<std::mutex> lock(mutex_);
  frames_[frame] = V;
  if (!has_faces_) {
    F_ = F;
    has_faces_ = true;
    if (UV) {
      UV_ = *UV;
      has_uv_ = true;
    }
  }
}

bool FrameMeshes::take(int frame, Eigen::MatrixXd& V) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = frames_.find(frame);
  if (it == frames_.end()) return false;
  V = std::move(it->second);
  frames_.erase(it);
  return true;
}

}  // namespace deform
