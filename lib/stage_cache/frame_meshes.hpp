#pragma once
// The meshes of a run's frames, kept for outputs that hold the whole sequence (output.gltf): the
// families add each frame's mesh as they solve it, the driver writes the sequence after the frames.
#include <Eigen/Core>
#include <map>
#include <mutex>

namespace deform {

/// What a job kind says of its sequence file beyond the frames (read once per .glb).
struct SequenceLayout {
  double fps = 24;            ///< frames per second: `fps`, or what the inputs say (a rig's file rate)
  /// 3#F by 2 per-corner texture coordinates where the inputs have them and the frame files do not
  /// carry them (a rig's, whose corners are welded by position); else empty
  Eigen::MatrixXd corner_uv;
};

/// Thread-safe: frames are solved several at once (solve_frames).
class FrameMeshes {
 public:
  /// Keep one frame's mesh. The triangulation and texture coordinates are the job's, the same for
  /// every frame; the first call's are kept.
  ///
  /// @param frame  frame number
  /// @param V      #V by 3 positions
  /// @param F      #F by 3 0-based vertex indices
  /// @param UV     optional #V by 2 texture coordinates (OBJ convention, v up)
  void add(int frame, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd* UV = nullptr);

  /// Move frame `frame`'s mesh into `V` (no copy of a long sequence). @return false if not kept
  bool take(int frame, Eigen::MatrixXd& V);

  /// The kept frames by number (call after the frames are solved).
  const std::map<int, Eigen::MatrixXd>& frames() const { return frames_; }
  const Eigen::MatrixXi& faces() const { return F_; }
  /// The texture coordinates, or nullptr if none were given.
  const Eigen::MatrixXd* uv() const { return has_uv_ ? &UV_ : nullptr; }

 private:
  std::mutex mutex_;
  std::map<int, Eigen::MatrixXd> frames_;
  Eigen::MatrixXi F_;
  Eigen::MatrixXd UV_;
  bool has_uv_ = false, has_faces_ = false;
};

}  // namespace deform
