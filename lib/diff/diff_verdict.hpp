#pragma once
// `deform diff A B`: compare two output files or two output folders and decide pass / warn / fail
// the way OpenImageIO's idiff does (docs/DESIGN.md section 5).
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diff/image_diff.hpp"
#include "diff/mesh_diff.hpp"

namespace deform {

/// Thresholds, as idiff's options of the same names. The error of a pixel is its largest channel
/// error |b - a|; the error of a vertex is its displacement |b_i - a_i| (in mesh units).
struct DiffThresholds {
  double fail = 1e-6;      ///< an error above this fails (idiff -fail, default 1e-6)
  double warn = 1e-6;      ///< an error above this warns (idiff -warn, default 1e-6)
  double failpercent = 0;  ///< FAIL only if more than this % of pixels/vertices fail (idiff -failpercent)
  double warnpercent = 0;  ///< WARN only if more than this % warn (idiff -warnpercent)
  /// any error above this fails, whatever failpercent says (idiff -hardfail, default off)
  double hardfail = std::numeric_limits<double>::infinity();
  /// any error above this warns, whatever warnpercent says (idiff -hardwarn, default off)
  double hardwarn = std::numeric_limits<double>::infinity();
};

/// Outcome of a comparison; the value is the exit code of `deform diff`.
enum class Verdict : int { pass = 0, warn = 1, fail = 2, unreadable = 4 };

/// "pass", "warn", "fail", "unreadable".
const char* verdict_name(Verdict v);

/// Verdict of a mesh comparison: FAIL if the counts or faces differ, a vertex is NaN, more than
/// failpercent % of the vertices move more than `fail`, or one moves more than `hardfail`; else
/// WARN if more than warnpercent % move more than `warn` or one more than `hardwarn`; else PASS.
/// Hausdorff and normal deviation are reported, not judged (with equal topology the largest
/// displacement bounds the Hausdorff distance anyway).
///
/// @param d  result of diff_meshes with the same warn/fail thresholds
/// @param t  thresholds
Verdict mesh_verdict(const MeshDiff& d, const DiffThresholds& t);

/// Verdict of an image comparison, as idiff: FAIL if the sizes or channel counts differ, a value is
/// NaN/inf in one image only (a NaN pixel is never acceptable in a render), more than failpercent %
/// of the pixels fail, or max > hardfail; else WARN if more than warnpercent % warn or
/// max > hardwarn (idiff's rule, its `-allowfailures` aside).
///
/// @param d  result of diff_images with the same warn/fail thresholds
/// @param t  thresholds
Verdict image_verdict(const ImageDiff& d, const DiffThresholds& t);

/// One compared pair (or a file present on one side only).
struct FileDiff {
  enum class Kind { mesh, image, missing, unreadable };
  std::string name;    ///< relative path inside the folders, or the file name of A
  std::string path_a;  ///< empty if only in B
  std::string path_b;  ///< empty if only in A
  Kind kind = Kind::unreadable;
  MeshDiff mesh;    ///< kind == mesh
  ImageDiff image;  ///< kind == image
  Verdict verdict = Verdict::fail;
  std::string message;  ///< why it is missing or unreadable; empty otherwise
};

/// Result of diff_paths: the pairs in name order and the overall verdict (the worst of them, with
/// unreadable > fail > warn > pass).
struct DiffReport {
  std::string path_a, path_b;
  DiffThresholds thresholds;
  std::vector<FileDiff> files;
  std::vector<std::string> skipped;  ///< files of other types in folders, not compared
  Verdict verdict = Verdict::pass;
  int exit_code() const { return static_cast<int>(verdict); }
};

/// Compare two files or two folders.
///
/// Files: meshes by extension .obj/.off/.ply (read without refusing NaN or degenerate faces, so
/// they can be reported), images by .exr/.png/.jpg/.jpeg/.tif/.tiff/.hdr/.bmp (case-insensitive).
/// Folders: every mesh or image file below A or B (recursively), paired by relative path; a file
/// present on one side only is a FAIL; files of other types (report.json with its timings, caches)
/// are listed in `skipped` and not compared. A missing path, a file compared with a folder, an
/// unreadable file, or two files of different kinds give `unreadable` (exit 4).
///
/// @param a  reference file or folder
/// @param b  file or folder to compare with it
/// @param t  thresholds
/// @return   the report; never throws for bad inputs (they become entries)
DiffReport diff_paths(const std::string& a, const std::string& b, const DiffThresholds& t = {});

/// The report as JSON: {"verdict", "exit_code", "a", "b", "thresholds", "skipped", "files": [...]}.
/// Each mesh entry has "kind":"mesh", "name", "a", "b", "verdict", "vertices", "faces" ([A, B]),
/// "counts_equal", "topology_equal", "max", "mean", "rms", "max_rel_bbox", "worst_vertex",
/// "hausdorff", "normal_deviation_deg", "worst_face", "nan_count", "warn_count", "fail_count";
/// each image entry "kind":"image", "name", "a", "b", "verdict", "size" ([w, h, channels] of A and
/// of B), "size_equal", "channels_equal", "mean", "rms", "psnr", "max", "max_pixel" ([x, y,
/// channel]), "warn_count", "fail_count", "nan_count"; missing/unreadable entries "message".
/// Figures that are undefined (NaN) or infinite (PSNR of identical images) are null.
nlohmann::json to_json(const DiffReport& report);

/// A few lines per compared pair and a last line with the overall verdict, for a terminal.
std::string to_text(const DiffReport& report);

}  // namespace deform
