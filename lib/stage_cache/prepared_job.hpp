#pragma once
// The stage model: a job runs precompute -> anchors -> solve, each stage's result cached by a content
// key (stage_cache.hpp). What a job kind hands to the frame driver after its first stages.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "stage_cache/frame_meshes.hpp"

namespace deform {

/// The stages of a job, in order; a run stops after `last` (`deform precompute|anchors|solve`).
enum class Stage { kPrecompute, kAnchors, kSolve };

struct PreparedJob {
  /// Solve one frame: compute and write its outputs (atomically), return its report entry
  /// (timings and quality figures). Throws Error on a failure of this frame. Empty unless the job
  /// was prepared for Stage::kSolve.
  std::function<nlohmann::json(int frame)> solve_frame;
  nlohmann::json summary;  ///< figures of the precompute (counts, timings, conditioning, notes)
  /// Set by the family when the job writes a sequence file (output.gltf): solve_frame adds each
  /// frame's mesh here, the driver writes the sequence after the frames (pipeline/gltf_output.hpp).
  std::shared_ptr<FrameMeshes> meshes;
};

/// What `deform preview` shows of a job beside its written frames (pipeline/preview_output.hpp).
struct Image;  // raster/image.hpp: a generated source image travels as a pointer (stage_cache does not read images)

struct PreviewScene {
  Eigen::MatrixXd V;      ///< #V by 3 rest positions: the camera frames their bounding box (every frame alike)
  Eigen::MatrixXi F;      ///< #F by 3 rest faces (the rest mesh, for --colour-by edge-ratio); empty = V is only a box
  bool y_down = false;    ///< the frames are in picture coordinates, +y down (planar jobs)
  std::string texture;    ///< the image the frames' texture coordinates index (a planar job's source), or ""
  std::shared_ptr<const Image> generated_texture;  ///< a source made by the job (a checkerboard), in place of `texture`
};

/// A planar job's rest triangulation for `deform preview` (JobKind::preview_planar_rest): every frame
/// mesh is the piecewise-linear map of it onto the frame (the same faces; --colour-by abs-derivative
/// and distortion, and the texture coordinates of a frame mesh that has none, such as a PLY).
struct PlanarPreviewRest {
  Eigen::MatrixXd V;  ///< #V by 3 rest positions of the shape points (z = 0, picture coordinates)
  Eigen::MatrixXi F;  ///< #F by 3 faces, those every frame mesh has
};

/// What `deform export` asks of a job kind: the data named `what` written to `path`.
struct ExportRequest {
  std::string what;       ///< weights | anchors | coords | rest (each kind lists what it has) | gltf (every kind)
  std::string path;       ///< the output file
  int function = 0;       ///< coords: the coordinate function, 0-based
  int resolution = 512;   ///< coords: pixels along the longer side of the cage's bounding box
  std::string frames;     ///< gltf: frame spec; empty = the job's frames
  /// coords: every function of `--function LIST` (pictures into a folder); empty = {function}
  std::vector<int> functions;
  bool has_frame = false;  ///< coords, derivative: `--frame` given
  int frame = 0;           ///< coords: also the pictures on g(Omega) of this frame; derivative: g' of it
  int bone = -1;           ///< weights as PLY: the one bone coloured (viridis), -1 = all (Fig. 2.1)
};

}  // namespace deform
