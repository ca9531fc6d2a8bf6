#pragma once
// Compact examples (thesis section 2.4): anchor faces chosen greedily so that the harmonic
// interpolation over the dual graph (eq. 2.5, uniform weights) of the anchors' 9 example scalars
// reconstructs every face; and the harmonic bases u_i of section 2.5 that replace the run-time solve.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "skinning/example_encoding.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// Uniform Laplacian of the dual graph (faces adjacent across a shared edge): L = deg I - A, PSD.
///
/// @param F  #F by 3 faces
/// @return   #F by #F
Eigen::SparseMatrix<double> dual_uniform_laplacian(const Eigen::MatrixXi& F);

/// Chosen anchors, in the order they were added.
struct AnchorSelection {
  std::vector<int> faces;      ///< #A face indices
  std::vector<double> error;   ///< #A reconstruction error of the face just before it became an anchor
                               ///< (radians for rotation anchors, Frobenius norm for skew anchors; 0 for seeds)
  std::vector<char> kind;      ///< #A 's' seed, 'r' rotation anchor, 'k' skew anchor
  double final_rotation_error = 0;  ///< max over faces and examples after selection, radians
  double final_skew_error = 0;      ///< same for S, Frobenius norm
  double field_error = 0;           ///< relative_field_error of the harmonic interpolation (eq. 2.5) of the
                                    ///< anchors' own values when the selection stopped; 0 with every face
  bool tolerance_met = false;       ///< a tolerance was given and field_error <= it
  int rounds = 0;                   ///< factorizations used
};

/// Relative RMS field error of reconstructed examples, the measure a selection tolerance bounds:
///
///   e = sqrt( sum_j sum_f |d'_j(f) - d_j(f)|^2 ) / sqrt( sum_j sum_f |d_j(f) - d_id|^2 )
///
/// over examples j and faces f, with d_j(f) the 9 encoded scalars of example j at face f (log Q in
/// radians, S), d'_j(f) their reconstruction, d_id the identity encoding (the rest pose), and
/// |d|^2 = |log Q|^2 + |S|_F^2 (S's off-diagonal entries counted twice). e = 0 reproduces the
/// uncompressed (100% anchors) fields exactly; e = 1 is as far off as the rest pose is from the examples.
///
/// @param truth          D encoded examples (#F by 9)
/// @param reconstructed  D reconstructions (#F by 9 each)
/// @return               e (0 if every example equals the rest pose)
double relative_field_error(const std::vector<EncodedExample>& truth, const std::vector<Eigen::MatrixXd>& reconstructed);

/// Greedy selection (section 2.4): start from spread seeds (farthest-point on the dual graph, at least
/// one per dual component), then rotation anchors (error: angle between the reconstructed and the true
/// rotation of a face, max over examples) up to half of the budget, then skew anchors (Frobenius
/// norm). Instead of one factorization per anchor each round adds up to half of the current count
/// of the worst faces, kept apart by a dual-graph radius matching the anchor spacing, so the whole
/// selection costs about a dozen factorizations.
///
/// With a tolerance the selection also stops once the relative_field_error of its interpolation is at
/// most `tolerance` (the rotation phase once the rotation columns alone are; the skew phase on all 9),
/// whichever of budget and tolerance comes first. A round adds up to half the anchors it has, so the
/// count reached may pass the fewest that would meet the tolerance by up to that half.
///
/// @param L          #F by #F dual_uniform_laplacian
/// @param adjacency  F rows of up to 3 neighbour faces (-1 padded), from the same F
/// @param examples   D encoded examples (#F by 9 each)
/// @param budget     most anchors, in [1, #F]; #F = every face
/// @param tolerance  relative field error to stop at; 0 = none (the budget alone)
/// @return           the selection
AnchorSelection select_anchors(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXi& adjacency,
                               const std::vector<EncodedExample>& examples, int budget, double tolerance = 0);

/// Fields of every face from anchor values through the (truncated) bases: d'(m) = sum_i u_i(m) d_i.
///
/// @param u       #F rows of (anchor index, weight) (harmonic_bases)
/// @param values  #A by c anchor values
/// @return        #F by c
Eigen::MatrixXd reconstruct_from_bases(const SparseWeights& u, const Eigen::MatrixXd& values);

/// Neighbour faces across each edge (-1 where the edge is a boundary or non-manifold).
///
/// @param F  #F by 3
/// @return   #F by 3
Eigen::MatrixXi dual_adjacency(const Eigen::MatrixXi& F);

/// Harmonic interpolation of anchor values (eq. 2.5): L d' = 0 with d' = d on the anchors.
///
/// @param L        #F by #F dual Laplacian
/// @param anchors  #A faces
/// @param values   #A by c values
/// @return         #F by c
Eigen::MatrixXd harmonic_interpolation(const Eigen::SparseMatrix<double>& L, const std::vector<int>& anchors,
                                       const Eigen::MatrixXd& values);

/// Most basis entries kept per face: the dual-graph bases are wide, so the cut-off alone keeps many
/// and the per-frame cost follows; the largest few carry the face (docs/PERFORMANCE_HISTORY.md,
/// "Context method: examples").
constexpr int kMaxBasisEntries = 8;

/// Harmonic bases u_i (section 2.5): L u_i = 0, u_i(c_j) = delta_ij, stored per face truncated like
/// the joint influences (largest values up to `cutoff`, at most `max_entries`, rescaled to 1; entries
/// below 1e-6 dropped first). Row m lists (anchor index i into `anchors`, u_i(m)).
///
/// @param L            #F by #F dual Laplacian
/// @param anchors      #A faces (every dual component holds one)
/// @param cutoff       in (0, 1]; 1 keeps every entry above the drop threshold
/// @param max_entries  cap per face; 0 = no cap
/// @return             #F rows
SparseWeights harmonic_bases(const Eigen::SparseMatrix<double>& L, const std::vector<int>& anchors, double cutoff,
                             int max_entries = 0);

}  // namespace deform
