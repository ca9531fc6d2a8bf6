#pragma once
// Figures that tell a good skinning from a collapsing one (report.json, benchmarks).
#include <Eigen/Core>
#include <vector>

namespace deform {

/// Signed volume enclosed by a closed, outward-oriented triangle mesh (divergence theorem); for an
/// open mesh it is the volume of the cone from the origin, still comparable between poses.
///
/// @param V  #V by 3 positions
/// @param F  #F by 3 faces
double signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

/// Smallest ratio deformed/rest of any edge length (each face's 3 edges): 1 for a rigid motion,
/// near 0 when a joint collapses.
///
/// @param rest      #V by 3 rest positions
/// @param deformed  #V by 3 deformed positions
/// @param F         #F by 3 faces
double min_edge_length_ratio(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed, const Eigen::MatrixXi& F);

}  // namespace deform

namespace deform {

/// Per-frame figures of a deformed mesh against its rest (report.json's `quality`, every skeletal method).
struct DeformationQuality {
  /// Deformed over rest signed volume, each about its own vertex centroid (so an open mesh's figure
  /// does not change under a translation); 0 when the rest encloses no volume (a flat mesh).
  double volume_ratio = 0;
  double min_edge_ratio = 0;  ///< smallest deformed/rest edge length (1 rigid, near 0 collapsed)
  double max_edge_ratio = 0;  ///< largest (1 rigid, large stretched)
  /// Faces that point against their neighbourhood in the deformed mesh but not at rest: the face's
  /// normal against the sum of the other faces' normals at its 3 corners (area weighted). A rigid
  /// motion inverts none; a fold-over at a collapsing joint does.
  long inverted_faces = 0;
};

/// The rest-side figures of DeformationQuality, computed once per rest mesh, so that each frame costs
/// one pass over the faces and vertices (the per-frame cost is in docs/PERFORMANCE.md).
class QualityReference {
 public:
  /// @param rest  #V by 3 rest positions
  /// @param F     #F by 3 faces (kept)
  QualityReference(const Eigen::MatrixXd& rest, const Eigen::MatrixXi& F);

  /// The figures of one deformed mesh.
  ///
  /// @param deformed  #V by 3 deformed positions (the rest's vertex order)
  /// @return          the figures; edges of zero rest length are skipped, ratios are 1 without edges
  DeformationQuality measure(const Eigen::MatrixXd& deformed) const;

 private:
  Eigen::MatrixXi F_;
  double rest_volume_ = 0;
  Eigen::VectorXd rest_inverse_length_;  // 3#F: 1 / rest length of edge c of face f, 0 if degenerate
  std::vector<char> rest_agrees_;        // #F: the rest face points with its neighbourhood
};

/// Signed volume about the vertices' centroid (signed_volume of V minus its centroid).
///
/// @param V  #V by 3 positions
/// @param F  #F by 3 faces
double centred_signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

/// Per face, whether its normal points with the area-weighted normals of the other faces at its corners.
///
/// @param V  #V by 3 positions
/// @param F  #F by 3 faces
/// @return   #F flags (1: agrees or has no neighbour)
std::vector<char> faces_agree_with_neighbourhood(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace deform
