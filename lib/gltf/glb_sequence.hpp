#pragma once
// A frame sequence as one binary glTF 2.0 file (.glb) that Blender, three.js and game engines play as
// an animation: a vertex cache in morph targets (layout: docs/DESIGN.md section 5.7).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace deform {

/// The .glb bytes of a sequence of meshes sharing one triangulation:
/// - one mesh (one node, one triangle primitive) holding frames[0] with area-weighted vertex normals
///   (vertex_normals, the same normals as the OBJ `vn`) and, with UV, TEXCOORD_0;
/// - one morph target per further frame k >= 1: POSITION = frames[k] - frames[0] and NORMAL = the
///   difference of the frames' vertex normals (so shading follows the motion; Blender recomputes its
///   own normals and ignores it), target names "frame NNNN" (extras.targetNames);
/// - one animation of the node's morph weights, a LINEAR sampler with one key per frame at
///   t = (frame_numbers[k] - frame_numbers[0]) / fps seconds whose weights are one-hot (key 0: all 0,
///   the base mesh; key k: target k at 1), so the sequence plays at the job's rate, and between keys
///   positions are the linear blend of the two frames.
/// Floats are 32-bit (glTF has no doubles): differences are formed in double and rounded once. The
/// bytes depend only on the arguments (no time stamp, no map order), so a run is reproducible.
///
/// @param F              #F by 3 0-based vertex indices, shared by every frame
/// @param frames         N >= 1 frames, each #V by 3 positions (frames[0]: the mesh itself)
/// @param frame_numbers  N frame numbers, increasing (the animation's key times)
/// @param fps            frames per second, > 0
/// @param UV             optional #V by 2 texture coordinates, OBJ convention (v up); stored as
///                       (u, 1 - v), glTF's image-down convention
/// @param generator      asset.generator text
/// @return               the whole file
/// @throws RuntimeFailure if a frame has another vertex count than frames[0] (another topology),
///         holds NaN or inf, an index is out of range, the frames are not increasing, or the file
///         would pass glTF's 4 GiB limit
std::string format_glb_sequence(const Eigen::MatrixXi& F, const std::vector<Eigen::MatrixXd>& frames,
                                const std::vector<int>& frame_numbers, double fps,
                                const Eigen::MatrixXd* UV = nullptr, const std::string& generator = "deform");

/// format_glb_sequence(...) written to `path` atomically (write_text_atomic: nothing half-written).
///
/// @param path  output file, .glb (folders are created)
/// @throws RuntimeFailure as format_glb_sequence, or if the file cannot be written
void write_glb_sequence(const std::string& path, const Eigen::MatrixXi& F, const std::vector<Eigen::MatrixXd>& frames,
                        const std::vector<int>& frame_numbers, double fps, const Eigen::MatrixXd* UV = nullptr,
                        const std::string& generator = "deform");

}  // namespace deform
