#pragma once
// Poisson stitching (thesis eq. 2.3): L [x y z] = div S. L depends only on the rest mesh, so it is
// factored once; each frame is a divergence gather and one back-substitution with 3 columns.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

#include "mesh/tri_mesh.hpp"
#include "skinning/laplacian_backend.hpp"

namespace deform {

/// How the translation left free by the gradients (eq. 2.3) is fixed.
enum class PinMode {
  /// Every pin vertex is Dirichlet, placed at its target (the thesis: the root bone's handle moves
  /// rigidly with the root transform).
  kRootHandle,
  /// All vertices follow the gradients; afterwards each connected component is translated so the
  /// centroid of its pin vertices lands on the centroid of their targets. Lets the root region follow
  /// gradients too (examples reproduce exactly).
  kTranslation,
};

/// Per-solve figures for the report.
struct PoissonStats {
  double relative_residual = 0;  ///< |L_ff x_f - b_f| / |b_f| (Frobenius over 3 columns); 0 if b_f = 0
};

/// The reduced Poisson system of a PoissonStitcher and its factor, as plain arrays: what the stage
/// cache stores so that a farm task restores the stitcher without assembling the Laplacian or
/// factoring it (the factorization was most of a warm skeletal task's setup).
struct PoissonFactor {
  Eigen::SparseMatrix<double, Eigen::RowMajor> Lff;  ///< nfree by nfree: L restricted to the free vertices
  Eigen::SparseMatrix<double, Eigen::RowMajor> Lfp;  ///< nfree by #fixed: coupling to the fixed vertices
  /// P L_ff P^T = L D L^T (SimplicialLDLT, AMD ordering):
  Eigen::VectorXi perm;  ///< nfree: P as indices, row i of L_ff goes to perm(i)
  Eigen::VectorXi lcol;  ///< nfree+1: column starts of the strictly lower part of L
  Eigen::VectorXi lrow;  ///< #nnz: row of each entry (greater than its column)
  Eigen::VectorXd lval;  ///< #nnz: value of each entry
  Eigen::VectorXd dinv;  ///< nfree: 1 / D
};

/// A read-only run of `size` values that something else owns (a mapped cache entry, a PoissonFactor).
template <typename T>
struct ArrayView {
  const T* data = nullptr;
  long size = 0;
  const T& operator[](long i) const { return data[i]; }
  Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> vector() const { return {data, size}; }
};

/// A read-only compressed-row sparse matrix over arrays that something else owns.
struct SparseRowView {
  long rows = 0, cols = 0;
  ArrayView<int> outer;    ///< rows+1 row starts
  ArrayView<int> inner;    ///< #nnz column indices
  ArrayView<double> value; ///< #nnz values
  Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> matrix() const {
    return {rows, cols, inner.size, outer.data, inner.data, value.data};
  }
};

/// The arrays of a PoissonFactor as views, with the owner that keeps them alive: the stitcher solves
/// from views so that a factor restored from the stage cache is used in place in the mapped entry
/// (no copy into fresh pages; each fresh page is a costly fault on a farm VM, docs/PERFORMANCE.md).
struct PoissonFactorView {
  SparseRowView Lff, Lfp;
  ArrayView<int> perm, lcol, lrow;
  ArrayView<double> lval, dinv;
  std::shared_ptr<const void> owner;  ///< keeps the arrays alive (a PoissonFactor, a mapped blob)
};

/// Views into `factor`, which the result keeps alive.
PoissonFactorView view_of(std::shared_ptr<const PoissonFactor> factor);
/// A copy of the viewed arrays (e.g. to edit a factor in a test).
PoissonFactor copy_of(const PoissonFactorView& view);

/// The factored Poisson system of one rest mesh and pin set.
class PoissonStitcher {
 public:
  /// Precompute: cotangent Laplacian blocks, their LDLT factor (AMD ordering) and per-corner area
  /// weighted gradients A_f grad(phi_c) that turn per-face 3x3 matrices into the divergence.
  ///
  /// @param rest    rest mesh, #V by 3 vertices, #F by 3 faces
  /// @param L       #V by #V cotangent Laplacian of `rest` (cotangent_laplacian)
  /// @param pins    #P distinct vertex indices (the root bone's handle); every connected component
  ///                must hold one
  /// @param mode    PinMode
  /// @param source  name used in error messages, may be empty
  /// @param backend who factors (kBySize: by the number of free vertices; tests force one)
  /// @throws InputError for no pins, a pin out of range or repeated, a component without a pin
  /// @throws RuntimeFailure if the factorization fails
  PoissonStitcher(const TriMesh& rest, const Eigen::SparseMatrix<double>& L, const std::vector<int>& pins,
                  PinMode mode, const std::string& source = {}, PoissonBackend backend = PoissonBackend::kBySize);

  /// Restore a stitcher from the factor of an earlier one with the same rest mesh, pins and mode
  /// (factor()): no Laplacian, no factorization; the per-corner gradients are rebuilt.
  ///
  /// @param factor  moved in; its shapes, indices and values are checked against the mesh and pins
  /// @throws InputError as the first constructor
  /// @throws RuntimeFailure if `factor` does not fit (a wrong size, an index out of range, a
  ///         non-finite value, perm no permutation); the message says what
  PoissonStitcher(const TriMesh& rest, PoissonFactor factor, const std::vector<int>& pins, PinMode mode,
                  const std::string& source = {});

  /// Same, solving from views into a factor kept alive by `factor.owner` (a mapped cache entry):
  /// nothing is copied. Checked as above.
  PoissonStitcher(const TriMesh& rest, PoissonFactorView factor, const std::vector<int>& pins, PinMode mode,
                  const std::string& source = {});

  /// Solve eq. 2.3 for one frame.
  ///
  /// @param S            #F deformation gradients (3x3 each; rotations R(f) for pure skinning,
  ///                     R(f) A_f with examples); face f's edges e map to S_f e
  /// @param pin_targets  #P by 3 target positions of the pins, in `pins` order
  /// @param stats        out (optional): relative residual; costs one sparse product when given
  /// @return             #V by 3 deformed vertex positions
  Eigen::MatrixXd solve(const std::vector<Eigen::Matrix3d>& S, const Eigen::MatrixXd& pin_targets,
                        PoissonStats* stats = nullptr) const;

  /// Solve eq. 2.3 from the divergence's per-corner terms instead of per-face matrices: a caller that
  /// forms S_f anyway (the context method, eq. 2.4) can apply it to the corner gradients itself and
  /// fold one 3x3 product into that, and the gather is then a sum of vectors.
  ///
  /// @param terms        3#F by 3, row 3f+c = S_f (A_f grad(phi_c)) with A_f grad(phi_c) =
  ///                     corner_gradients()[3f+c]
  /// @param pin_targets  as solve
  /// @param stats        as solve
  /// @return             #V by 3; equal to solve(S, ...) up to rounding
  Eigen::MatrixXd solve_corner_terms(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& terms,
                                     const Eigen::MatrixXd& pin_targets, PoissonStats* stats = nullptr) const;

  /// The area-weighted corner gradients A_f grad(phi_c) of the rest mesh.
  ///
  /// @return  3#F vectors, entry 3f+c for corner c of face f
  const std::vector<Eigen::Vector3d>& corner_gradients() const { return grad_; }

  /// The right-hand side div S (eq. 2.3) in the sign convention of cotangent_laplacian:
  /// b_i = sum over faces f at i of A_f * S_f * grad(phi_i on f).
  ///
  /// @param S  #F 3x3 matrices
  /// @return   #V by 3
  Eigen::MatrixXd divergence(const std::vector<Eigen::Matrix3d>& S) const;

  /// The reduced Laplace solve of eq. 2.3 alone, for any right-hand side: x_f = L_ff^{-1} b_f on the
  /// free vertices, 0 at the fixed ones (pins, or one vertex per component with translation pins),
  /// no translation correction. It is the derivative of solve() with respect to the divergence and,
  /// being symmetric (E L_ff^{-1} E^T), its own adjoint: the anchor values' vertex-space fit uses
  /// it both ways (anchor_vertex_fit.hpp). In poisson_stitch_adjoint.cpp.
  ///
  /// @param b  #V by 3
  /// @return   #V by 3
  Eigen::MatrixXd solve_reduced(const Eigen::MatrixXd& b) const;

  /// solve_reduced for 1 to 4 right-hand sides in one sweep of the factor: *X[k] = solve_reduced(*b[k]),
  /// the same values (ldlt_substitute does the same operations per column for any column count).
  ///
  /// @param b     1 to 4 pointers to #V by 3
  /// @param X     as many outputs, #V by 3 (resized if needed); none may alias a b
  /// @param work  scratch, kept by the caller between calls
  /// @throws InternalError for a wrong count or size (a bug in the caller)
  void solve_reduced(const std::vector<const Eigen::MatrixXd*>& b, const std::vector<Eigen::MatrixXd*>& X,
                     std::vector<double>& work) const;

  /// divergence(S) written into b, the same values (b is resized if needed, then reused).
  ///
  /// @param S  #F 3x3 matrices
  /// @param b  out: #V by 3
  void divergence(const std::vector<Eigen::Matrix3d>& S, Eigen::MatrixXd& b) const;

  /// The adjoint of divergence(): <divergence(S), y> = sum_f <S_f, G_f>_F for G = divergence_adjoint(y),
  /// G_f = sum over the corners c of f of y_{F(f,c)} (A_f grad(phi_c))^T. In poisson_stitch_adjoint.cpp.
  ///
  /// @param y  #V by 3
  /// @return   #F 3x3 matrices
  std::vector<Eigen::Matrix3d> divergence_adjoint(const Eigen::MatrixXd& y) const;

  /// Face f's matrix of divergence_adjoint(y) alone (the same values), so that a caller can use it
  /// inside its own per-face loop without a #F vector of matrices. Sizes are not checked.
  ///
  /// @param y  #V by 3
  /// @param f  face index
  /// @return   G_f
  Eigen::Matrix3d divergence_adjoint_of_face(const Eigen::MatrixXd& y, long f) const {
    Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
    for (int c = 0; c < 3; ++c) g.noalias() += y.row(F_(f, c)).transpose() * grad_[3 * f + c].transpose();
    return g;
  }

  /// Pin targets of one bone's motion (rigid, or affine when the pose scales): `transform` applied
  /// to the rest positions of the pins.
  ///
  /// @param transform  e.g. the root bone's absolute transform
  /// @return           #P by 3
  Eigen::MatrixXd rigid_pin_targets(const Eigen::Affine3d& transform) const;

  const std::vector<int>& pins() const { return pins_; }
  PinMode mode() const { return mode_; }
  long factor_nonzeros() const { return f_.lval.size; }
  /// The backend that factored (kSimplicialLdlt or kCholmodSupernodal), kBySize if restored from a factor.
  PoissonBackend factored_by() const { return factored_by_; }
  /// The reduced system and its factor, to store (the second and third constructors restore from it).
  const PoissonFactorView& factor() const { return f_; }

 private:
  using RowMatrix3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  /// Everything but the reduced blocks and the factor: checks, pins, components, corner gradients.
  void set_up(const TriMesh& rest, const std::string& source);
  void factor_laplacian(const Eigen::SparseMatrix<double>& L, PoissonBackend backend);
  /// Why f_ does not fit this mesh and pin set, or "".
  std::string factor_misfit() const;
  void back_substitute(RowMatrix3& y) const;
  /// solve and solve_corner_terms after the divergence: b is #V by 3.
  Eigen::MatrixXd solve_divergence(const Eigen::MatrixXd& b, const Eigen::MatrixXd& pin_targets,
                                   PoissonStats* stats) const;

  Eigen::MatrixXd rest_V_;
  Eigen::MatrixXi F_;
  std::vector<int> pins_;
  PinMode mode_;
  int nv_ = 0, nfree_ = 0;
  std::vector<int> free_index_;  // #V: index among free unknowns, -1 if fixed
  std::vector<int> free_vertex_; // nfree: the vertex of each unknown
  // Divergence gather: vertex i's corners are corner_[corner_offset_[i] .. corner_offset_[i+1]),
  // each corner 3f+c with its area-weighted gradient grad_[3f+c].
  std::vector<int> corner_offset_, corner_;
  std::vector<Eigen::Vector3d> grad_;
  std::vector<int> fixed_;  // vertices held fixed: all pins, or one per component
  // Reduced system: L_ff (for the residual), L_fp coupling to Dirichlet pins (root-handle mode), and
  // the LDLT factor copied into plain CSC arrays so one pass over L serves all 3 columns (Eigen's
  // sparse triangular solve walks the factor once per column). Views: into the stitcher's own
  // PoissonFactor when it factored, into the cache entry when restored.
  PoissonFactorView f_;
  PoissonBackend factored_by_ = PoissonBackend::kBySize;
  // Translation mode: component of each vertex, pins per component.
  Eigen::VectorXi comp_;
  std::vector<std::vector<int>> comp_pins_;  // indices into pins_
};

}  // namespace deform
