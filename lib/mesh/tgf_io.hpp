#pragma once
// Trivial Graph Format skeletons as libigl writes them (data/skinning/FORMAT.md).
#include <Eigen/Core>
#include <string>

namespace deform {

/// A skeleton: joints at rest and bones between them. Bone k is the k-th edge line of the file.
struct TgfSkeleton {
  Eigen::MatrixXd joints;  ///< #J by 3 rest positions
  Eigen::MatrixXi bones;   ///< #B by 2 (parent joint, child joint), 0-based
};

/// Read a TGF skeleton.
///
/// Joint lines `index x y z [extra columns]` (1-based index; the extra columns are ignored without
/// being parsed: the hand's file holds garbage such as 2.7982368e+199 and denormals there), a line
/// `#`, then bone lines `parent child` (1-based joint indices, extra columns ignored), optionally
/// closed by another `#` line. Blank lines are skipped.
///
/// @param path  file to read
/// @return      skeleton with 0-based bone indices
/// @throws InputError naming the file and line: missing file, no `#` separator, non-numeric or
///         non-finite coordinate, joint indices not 1..#J in order, bone naming a joint that does
///         not exist, a bone from a joint to itself, a joint with two parent bones, a cycle of
///         bones (forward kinematics needs a forest), no joints.
TgfSkeleton read_tgf(const std::string& path);

/// Write a TGF skeleton atomically (write_file_atomic), coordinates in shortest round-trip form,
/// so read_tgf(write_tgf(S)) == S exactly.
///
/// @param path      file to write
/// @param skeleton  #J by 3 joints, #B by 2 0-based bones
/// @throws RuntimeFailure if it cannot be written or a bone index is out of range
void write_tgf(const std::string& path, const TgfSkeleton& skeleton);

}  // namespace deform
