#pragma once
// Pictures of a comparison, `deform diff A B --image DIR` (docs/DESIGN.md section 5, "Diff
// pictures"): for every compared image pair its absolute-difference image (as `idiff -o D -abs
// [-scale K]`), for every compared mesh pair mesh B coloured by each vertex's distance to A (PLY with
// vertex colours and the distance as a property). The verdict is decided before and without them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/colour_map.hpp"
#include "diff/diff_verdict.hpp"
#include "mesh/tri_mesh.hpp"

namespace deform {

/// Mesh B coloured by a per-vertex scalar, with what a colour bar and a caption need: the one
/// thing both the PLY and a rendered preview of a mesh diff are made of.
struct ColouredMesh {
  TriMesh mesh;                                         ///< B: #V by 3, #F by 3
  Eigen::VectorXd value;                                ///< #V per-vertex distance to A (NaN: none)
  Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> rgb;  ///< #V colours: palette of value / hi
  Palette palette = Palette::kViridis;
  double lo = 0, hi = 0;  ///< the colour bar's range (value lo -> colour 0, hi -> colour 1)
  std::string quantity;   ///< what value is, e.g. "displacement |b_i - a_i|"
  std::string caption;    ///< the verdict's figure, e.g. "FAIL: max displacement 0.1 at vertex 7"
};

/// Per-vertex distance of B to A, coloured (viridis from 0 to its largest value).
///
/// With equal vertex counts the distance of vertex i is its displacement |b_i - a_i| (the figure
/// the verdict judges); otherwise it is the exact distance of b_i to the surface of A (the samples
/// of the vertex-sampled Hausdorff distance). A vertex non-finite in A or B has NaN (mid grey).
/// With no vertex moved (hi = 0) every vertex has the palette's colour 0.
///
/// @param a, b     the compared meshes (#Va, #Vb vertices)
/// @param verdict  the pair's verdict, and `d` its figures, for the caption
ColouredMesh mesh_distance_colours(const TriMesh& a, const TriMesh& b, const MeshDiff& d, Verdict verdict);

/// How `deform diff --image` writes its pictures.
struct DiffPictureOptions {
  std::string dir;     ///< the folder (made if missing)
  double scale = 1.0;  ///< factor of the difference images (idiff -scale), finite and > 0
};

/// One picture written, or why a pair has none.
struct DiffPicture {
  std::string name;     ///< the pair's name in the report
  std::string path;     ///< the file written; empty if none
  std::string skipped;  ///< why none (sizes differ, NaN vertices, missing file); empty if written
};

/// Create `dir` if needed and check that files can be made in it (a probe file, removed again).
/// @throws RuntimeFailure naming the folder if it is a file, cannot be made or is not writable
void prepare_picture_folder(const std::string& dir);

/// Write the pictures of every compared pair of `report` below options.dir, in report order:
/// image pair NAME -> DIR/NAME.diff.exr (float EXR, difference_image), mesh pair NAME ->
/// DIR/NAME.diff.ply (write_coloured_ply of mesh_distance_colours: colours, property `distance`,
/// comments with the colour range and the caption). The inputs are read again (the report keeps no
/// pixels). Each file is written atomically.
///
/// @param report   result of diff_paths
/// @param options  folder and scale
/// @return         one entry per mesh or image pair
/// @throws RuntimeFailure if a file cannot be written
std::vector<DiffPicture> write_diff_pictures(const DiffReport& report, const DiffPictureOptions& options);

}  // namespace deform
