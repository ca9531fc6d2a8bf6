#pragma once
// A parsed, validated job file (docs/DESIGN.md section 3; every field documented in configs/README.md and
// configs/schema.json). Paths are absolute, resolved against the job file's folder.
#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/key_interpolation.hpp"

namespace deform {

/// Where and what a job writes. Patterns hold a frame token (`#`, `@`, `%04d`).
struct OutputSpec {
  std::string mesh;    ///< OBJ (or .ply) pattern; empty = no mesh output
  std::string image;   ///< EXR pattern (planar jobs); empty = no image output
  std::string report;  ///< report.json path; empty = no report
  std::string gltf;    ///< one binary glTF 2.0 file (.glb) of the run's frames; empty = none (needs `mesh`)
  bool normals = true; ///< OBJ meshes carry per-vertex normals (`vn`)
  bool half = true;    ///< EXR pixel type: half (true) or float
  int width = 0, height = 0;  ///< planar output frame; 0 = the source image's size
};

/// A geometric handle selector: the vertices inside a sphere or box belong to `bone`'s handle.
struct SelectorSpec {
  int bone = 0;
  std::string shape;             ///< "sphere" or "box"
  Eigen::Vector3d center{0, 0, 0};
  double radius = 0;
  Eigen::Vector3d min{0, 0, 0}, max{0, 0, 0};
  std::string json_path;         ///< for error messages
};

/// An inline joint of a skeleton given in the job instead of a TGF file.
struct JointSpec {
  Eigen::Vector3d position;
  int parent = -1;  ///< joint index; -1 for a root joint
};

/// A rotation-vector keyframe: per bone an axis * angle in DEGREES, relative to the parent bone.
struct PoseKey {
  int frame = 0;
  std::vector<int> bones;                   ///< bones named by this key; the others are not rotated
  std::vector<Eigen::Vector3d> rotations;   ///< per named bone: axis * angle in degrees
  std::vector<int> translation_bones;       ///< bones given a local translation; the others get none
  std::vector<Eigen::Vector3d> translations;  ///< per such bone: in the parent's frame, mesh units
  std::vector<int> scale_bones;             ///< bones given a local scale; the others keep 1
  std::vector<Eigen::Vector3d> scales;      ///< per such bone: positive scales along the rest x, y, z
  bool has_interpolation = false;           ///< the key names its own `interpolation`
  KeyInterpolation interpolation = KeyInterpolation::kLinear;  ///< of the segment leaving the key
  std::string json_path;                    ///< for error messages (e.g. a bone index out of range)
};

/// The fields every skeletal job has. The method's own fields (a context method's examples and
/// anchors) are read by the method's unit from `json` when the job is prepared, validated or listed
/// (make_skeletal_method), so that a method is one unit: its fields, checks, stages and solve.
struct SkeletalJob {
  std::string rest;                     ///< rest mesh file
  std::string skeleton;                 ///< TGF file; empty if `joints` is used
  std::vector<JointSpec> joints;        ///< inline skeleton (bones = joint -> parent edges)
  std::string handles;                  ///< DMAT per-vertex bone index; empty if selectors are used
  std::vector<SelectorSpec> selectors;
  std::string method = "poisson";       ///< a name of the skeletal method registry (skeletal_methods.cpp)
  std::string pin = "translation";      ///< translation | root-handle | all-handles
  int root = -1;                        ///< root bone; -1 = the bone leaving the root joint with a handle
  double cutoff = 0.95;                 ///< per-face truncation of influences (section 2.5); 1 = off
  bool repair = false;                  ///< let the mesh loader remove zero-area faces
  // Poses: either a DMAT of quaternions (K rows per frame) or rotation-vector keys.
  std::string pose_dmat;
  int pose_ramp = 0;                    ///< >0: the DMAT holds one target pose, reached by slerp over this many frames
  int first_frame = 1;                  ///< frame number of the DMAT's first pose
  std::vector<PoseKey> keys;
  /// Job-level `interpolation` of the keys (a key's own overrides it for the segment leaving it)
  KeyInterpolation interpolation = KeyInterpolation::kLinear;
  // A rig file (FBX, glTF, .x, ... through assimp) in place of rest + skeleton + handles + poses.
  std::string rig;                      ///< rig file; empty for the classic inputs
  std::string rig_mesh;                 ///< "" = every skinned mesh merged, else one mesh by name
  std::string animation;                ///< "" = the first, a decimal index, or a name
  std::string weights = "harmonic";     ///< harmonic (eq. 2.1 fields) | asset (the rig file's skin weights)
  std::shared_ptr<const nlohmann::json> json;  ///< the whole job object, for the method's own fields
  std::vector<std::string> common_fields;      ///< top-level fields the job parser has read
};

/// A keyframe of a planar job: its frame. What the key holds (a target cage, control-point targets,
/// handle rotations) belongs to the method and is read by its unit (planar_job/planar_method.hpp) from
/// the key's object, `(*PlanarJob::json)["keys"][i]`.
struct PlanarKey {
  int frame = 0;
  std::string json_path;  ///< e.g. "/keys/2"
  /// How the segment leaving this key is interpolated: the key's `"interpolation"`, else the job's
  /// (every key kind of every method alike: cage, control and angle keys).
  KeyInterpolation interpolation = KeyInterpolation::kLinear;
};

/// The fields every planar job has. The method's own fields (control points, lambda, singular
/// vertices, ...) and the contents of its keys are read by the method's unit from `json` when the job
/// is prepared, validated or listed (make_planar_method), so that a method is one unit: its fields,
/// keys, checks, precompute and per-frame map together.
/// A procedurally generated source image (`"checkerboard": {"size": [w, h], "squares": n}`): n
/// squares across the width, each (w / n) px on a side, alternating dark and light from a dark one
/// at the top left (planar_job/checkerboard_image.hpp). width == 0: the job has none.
struct CheckerboardSource {
  int width = 0, height = 0;  ///< image size in pixels, 1..kMaxCheckerboardSide each
  int squares = 0;            ///< squares across the width, 1..width
};

/// The largest side of a generated checkerboard (a 4096^2 RGBA float image is 256 MB).
constexpr int kMaxCheckerboardSide = 4096;

struct PlanarJob {
  std::string image;                 ///< source image; empty if only a mesh is deformed
  CheckerboardSource checkerboard;   ///< generated source image in place of `image` (width 0: none)
  std::string mesh;                  ///< optional 2D OBJ (z = 0) mapped vertex by vertex
  Eigen::VectorXcd cage;             ///< cage vertices in pixel coordinates (as given; oriented later)
  std::string cage_obj;              ///< cage from an OBJ polyline instead; both empty: no "cage"
                                     ///< (the whole image, for a method that needs no cage)
  std::string method = "cauchy-green";  ///< a name of the planar method registry (planar_methods.cpp)
  double density = 8.0;              ///< triangulation: longest edge in pixels
  std::string precision = "double";  ///< coordinate matrix storage: double | float
  int supersamples = 4;              ///< antialiasing: samples per pixel side
  KeyInterpolation interpolation = KeyInterpolation::kLinear;  ///< `"interpolation"`: the keys' default mode
  std::vector<PlanarKey> keys;       ///< at least one, frames increasing; a job without "keys" has
                                     ///< one, frame 1 (json_path "/keys"), and no key objects
  std::shared_ptr<const nlohmann::json> json;  ///< the whole job object, for the method's fields
  std::vector<std::string> common_fields;      ///< top-level fields the job parser has read
};

struct Job {
  std::string file;       ///< the job file as given
  std::string dir;        ///< its folder (absolute)
  std::string kind;       ///< skeletal | planar
  std::string frames;     ///< default frame spec; empty = every frame the poses/keys define
  std::string cache_dir;  ///< stage cache folder (absolute)
  std::string inputs_from;  ///< `inputs_from`: the command that makes generated inputs, named when one is missing
  double fps = 24;        ///< `fps`: frames per second of the sequence (glTF animation times (n - first) / fps)
  bool fps_given = false; ///< whether the job gave `fps` (a rig job otherwise takes its file's rate)
  OutputSpec output;
  SkeletalJob skeletal;
  PlanarJob planar;
};

/// Read and validate a job file. Every error names the file and the JSON path of the bad field.
/// @throws JobError (exit 2)
Job load_job(const std::string& path);

/// Parse a job from JSON text (`file` names it in errors; relative paths resolve against `dir`).
Job parse_job(const std::string& text, const std::string& file, const std::string& dir);

}  // namespace deform
