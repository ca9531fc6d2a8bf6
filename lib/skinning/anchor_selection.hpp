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
  int rounds = 0;                   ///< factorizations used
};

/// Greedy selection (section 2.4): start from spread seeds (farthest-point on the dual graph, at least
/// one per dual component), then rotation anchors (error: angle between the reconstructed and the true
/// rotation of a face, max over examples) up to half of the budget, then skew anchors (Frobenius
/// norm). Instead of one factorization per anchor each round adds up to half of the current count
/// of the worst faces, kept apart by a dual-graph radius matching the anchor spacing, so the whole
/// selection costs about a dozen factorizations.
///
/// @param L         #F by #F dual_uniform_laplacian
/// @param adjacency F rows of up to 3 neighbour faces (-1 padded), from the same F
/// @param examples  D encoded examples (#F by 9 each)
/// @param budget    number of anchors, in [1, #F]; #F = every face
/// @return          the selection
AnchorSelection select_anchors(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXi& adjacency,
                               const std::vector<EncodedExample>& examples, int budget);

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

/// Most basis entries kept per face: the dual-graph bases are wide (on the human at 2% anchors a 0.95
/// cut-off still keeps 38 per face, and the per-frame reconstruction cost follows), so the largest
/// few carry the face; with least-squares anchor values the loss is small (docs/PERFORMANCE.md).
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
