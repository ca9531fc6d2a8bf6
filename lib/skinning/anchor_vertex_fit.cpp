#include "skinning/anchor_vertex_fit.hpp"

#include <Eigen/SparseCore>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/anchor_selection.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/mesh_components.hpp"

namespace deform {
namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& w) {
  Eigen::Matrix3d K;
  K << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
  return K;
}

Eigen::Matrix3d symmetric_of(const double* s) {  // xx yy zz xy xz yz
  Eigen::Matrix3d S;
  S << s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2];
  return S;
}

/// Right Jacobian of the exp map, J_r(r) = I - b [r]x + c [r]x^2 with b = (1 - cos t)/t^2 and
/// c = (t - sin t)/t^3: exp([r + e]x) = exp([r]x) exp([J_r e]x) + O(|e|^2).
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& r) {
  const double t2 = r.squaredNorm();
  double a, b;
  rodrigues_coefficients(t2, a, b);
  // c = (1 - a)/t^2, as a series where the difference cancels (t < 0.1).
  const double c = t2 < 1e-2 ? (1.0 / 6) - t2 * (1.0 / 120) + t2 * t2 * (1.0 / 5040) : (1 - a) / t2;
  const Eigen::Matrix3d K = cross_matrix(r);
  return Eigen::Matrix3d::Identity() - b * K + c * K * K;
}

/// The linearisation of one face at its current fields: G = R exp([r]x) S and the parts of dG.
struct FaceLinearisation {
  Eigen::Matrix3d RE;  // R(f) exp([r]x)
  Eigen::Matrix3d S;
  Eigen::Matrix3d Jr;
};

/// Per-component mean removal, the projection C of the objective (symmetric, idempotent).
struct ComponentCentering {
  Eigen::VectorXi comp;
  std::vector<double> count;
  void apply(Eigen::MatrixXd& X) const {
    std::vector<Eigen::RowVector3d> mean(count.size(), Eigen::RowVector3d::Zero());
    for (Eigen::Index v = 0; v < X.rows(); ++v) mean[comp(v)] += X.row(v);
    for (size_t c = 0; c < count.size(); ++c) mean[c] /= count[c];
    for (Eigen::Index v = 0; v < X.rows(); ++v) X.row(v) -= mean[comp(v)];
  }
};

double squared_norm(const Eigen::MatrixXd& M) {  // in index order: deterministic
  double s = 0;
  const double* p = M.data();
  for (Eigen::Index i = 0; i < M.size(); ++i) s += p[i] * p[i];
  return s;
}

}  // namespace

Eigen::Matrix3d decoded_transform_derivative(const double* d, const double* e) {
  const Eigen::Vector3d r(d[0], d[1], d[2]);
  const Eigen::Matrix3d E = decode_transform(Eigen::Matrix<double, 1, 9>(d[0], d[1], d[2], 1, 1, 1, 0, 0, 0).data());
  const Eigen::Matrix3d S = symmetric_of(d + 3);
  return E * (cross_matrix(right_jacobian(r) * Eigen::Vector3d(e[0], e[1], e[2])) * S + symmetric_of(e + 3));
}

namespace {

/// Up to 4 examples' fits in lockstep (fit_anchor_values_to_vertices): the constructor checks the
/// batch and builds what the fits share (the centring C, U^T, the per-example buffers); run()
/// follows each fit's own Gauss-Newton and CGLS iterations, which stop where the fit alone would,
/// and only their Poisson solves share a sweep of the factor.
class VertexFitBatch {
 public:
  VertexFitBatch(const SkeletalDeformer& rig, const std::vector<VertexFitExample>& examples,
                 const SparseWeights& bases);
  std::vector<VertexFitResult> run(const VertexFitOptions& options);

 private:
  // #F by 9 fields are row-major, so that a face reads its 9 scalars contiguously.
  using RowMatrix9 = Eigen::Matrix<double, Eigen::Dynamic, kEncodedColumns, Eigen::RowMajor>;
  /// One example's fit: its linearisation and CGLS vectors. Everything the CGLS loop touches is
  /// allocated once, so that the loop allocates nothing.
  struct Fit {
    std::vector<FaceLinearisation> lin;
    std::vector<Eigen::Matrix3d> G;  // G(x) in residual, dG in jacobian
    RowMatrix9 values_rows, face_rows;
    Eigen::MatrixXd b, yc, z;
    Eigen::MatrixXd x, r, dx, res, s, p, q;
    double best = 0, gamma = 0;
    bool stepping = true, iterating = false;
    VertexFitResult out;
  };

  void start_fits();
  void start_cgls();
  void cgls_iteration();
  void try_steps();
  void solve_batch();
  void reconstruct(Fit& w, const Eigen::MatrixXd& x);
  Eigen::MatrixXd residual(Fit& w, const VertexFitExample& ex, const Eigen::MatrixXd& x);
  void jacobian_before(Fit& w, const Eigen::MatrixXd& dx, Eigen::MatrixXd& y);
  void jacobian_t_before(Fit& w, const Eigen::MatrixXd& y);
  void jacobian_t_after(Fit& w, Eigen::MatrixXd& g);

  const SkeletalDeformer& rig_;
  const PoissonStitcher& st_;
  const std::vector<VertexFitExample>& examples_;
  const SparseWeights& bases_;
  long nf_ = 0, nv_ = 0;
  int A_ = 0;
  ComponentCentering C_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> Ut_;  // U^T, #A by #F
  std::vector<Fit> fits_;
  std::vector<double> work_;
  // The examples' reduced solves, queued for one sweep of the factor (the same values as one by one).
  std::vector<const Eigen::MatrixXd*> solve_in_;
  std::vector<Eigen::MatrixXd*> solve_out_;
};

VertexFitBatch::VertexFitBatch(const SkeletalDeformer& rig, const std::vector<VertexFitExample>& examples,
                               const SparseWeights& bases)
    : rig_(rig), st_(rig.stitcher()), examples_(examples), bases_(bases), nf_(rig.rest().F.rows()) {
  const int K = static_cast<int>(examples.size());
  if (K < 1 || K > 4)
    throw InternalError("fit_anchor_values_to_vertices",
                        "the vertex fit takes 1 to 4 examples at once, got " + std::to_string(K));
  A_ = static_cast<int>(examples[0].start->rows());
  nv_ = examples[0].target->rows();
  C_.comp = vertex_components(rig.rest().F, static_cast<int>(nv_));
  C_.count.assign(nv_ ? C_.comp.maxCoeff() + 1 : 0, 0.0);
  for (Eigen::Index v = 0; v < C_.comp.size(); ++v) C_.count[C_.comp(v)] += 1;
  // U^T as a sparse matrix: summed per anchor in a fixed order, the same bytes for any thread count.
  std::vector<Eigen::Triplet<double>> t;
  for (int m = 0; m < bases.rows(); ++m)
    for (int e = bases.offset[m]; e < bases.offset[m + 1]; ++e) t.emplace_back(bases.bone[e], m, bases.weight[e]);
  Ut_.resize(A_, nf_);
  Ut_.setFromTriplets(t.begin(), t.end());
  Ut_.makeCompressed();  // (already is: jacobian_t_after reads the arrays directly)
  fits_.resize(K);
  for (Fit& w : fits_) {
    w.lin.resize(nf_);
    w.G.resize(nf_);
    w.values_rows.resize(A_, kEncodedColumns);
    w.face_rows.resize(nf_, kEncodedColumns);
  }
}

std::vector<VertexFitResult> VertexFitBatch::run(const VertexFitOptions& options) {
  start_fits();
  for (int step = 0; step < options.gauss_newton; ++step) {
    // CGLS on min |J dx + r|^2 (lin holds the linearisation at x).
    start_cgls();
    for (int it = 0; it < options.cgls; ++it) cgls_iteration();
    try_steps();
  }
  std::vector<VertexFitResult> out;
  for (Fit& w : fits_) {
    w.out.rms = std::sqrt(w.best / static_cast<double>(nv_));
    out.push_back(std::move(w.out));
  }
  return out;
}

/// Each fit's residual at its start.
void VertexFitBatch::start_fits() {
  for (size_t k = 0; k < fits_.size(); ++k) {
    Fit& w = fits_[k];
    w.out.values = *examples_[k].start;
    w.r = residual(w, examples_[k], *examples_[k].start);
    w.best = squared_norm(w.r);
    w.out.start_rms = std::sqrt(w.best / static_cast<double>(nv_));
    w.x = *examples_[k].start;
  }
}

/// CGLS's first direction, s = J^T (-r), for every fit still stepping.
void VertexFitBatch::start_cgls() {
  for (Fit& w : fits_) {
    if (!w.stepping) continue;
    w.dx = Eigen::MatrixXd::Zero(A_, kEncodedColumns);
    w.res = -w.r;
    jacobian_t_before(w, w.res);
  }
  solve_batch();
  for (Fit& w : fits_) {
    if (!w.stepping) continue;
    jacobian_t_after(w, w.s);
    w.p = w.s;
    w.gamma = squared_norm(w.s);
    w.iterating = true;
  }
}

/// One CGLS iteration of every fit still iterating: q = J p, the step along p, s = J^T res.
void VertexFitBatch::cgls_iteration() {
  for (Fit& w : fits_) {
    if (!w.stepping || !w.iterating) continue;
    if (!(w.gamma > 0)) {
      w.iterating = false;
      continue;
    }
    jacobian_before(w, w.p, w.q);
  }
  solve_batch();
  for (Fit& w : fits_) {
    if (!w.stepping || !w.iterating) continue;
    C_.apply(w.q);
    const double qq = squared_norm(w.q);
    if (!(qq > 0)) {
      w.iterating = false;
      continue;
    }
    const double alpha = w.gamma / qq;
    w.dx += alpha * w.p;
    w.res -= alpha * w.q;
    jacobian_t_before(w, w.res);
  }
  solve_batch();
  for (Fit& w : fits_) {
    if (!w.stepping || !w.iterating) continue;
    jacobian_t_after(w, w.s);
    const double next = squared_norm(w.s);
    w.p = w.s + (next / w.gamma) * w.p;
    w.gamma = next;
  }
}

/// Keep each fit's Gauss-Newton step x + dx if it lowers the error; a fit without gain stops.
void VertexFitBatch::try_steps() {
  for (size_t k = 0; k < fits_.size(); ++k) {
    Fit& w = fits_[k];
    if (!w.stepping) continue;
    const Eigen::MatrixXd trial = w.x + w.dx;
    const Eigen::MatrixXd rt = residual(w, examples_[k], trial);
    const double e = squared_norm(rt);
    if (!(e < w.best)) {  // no gain: keep the last accepted values
      w.stepping = false;
      continue;
    }
    w.best = e;
    w.x = trial;
    w.r = rt;
    w.out.values = w.x;
    ++w.out.steps;
  }
}

void VertexFitBatch::solve_batch() {
  if (solve_in_.empty()) return;
  st_.solve_reduced(solve_in_, solve_out_, work_);
  solve_in_.clear();
  solve_out_.clear();
}

/// face_rows = reconstruct_from_bases(bases, x), the same sums in the same order, per face.
void VertexFitBatch::reconstruct(Fit& w, const Eigen::MatrixXd& x) {
  w.values_rows = x;
  const SparseWeights& bases = bases_;
  parallel_for(nf_, 2048, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) {
      double acc[kEncodedColumns] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      for (int k = bases.offset[f]; k < bases.offset[f + 1]; ++k) {
        const double wk = bases.weight[k];
        const double* v = w.values_rows.data() + static_cast<long>(kEncodedColumns) * bases.bone[k];
        for (int c = 0; c < kEncodedColumns; ++c) acc[c] += wk * v[c];
      }
      double* out = w.face_rows.data() + static_cast<long>(kEncodedColumns) * f;
      for (int c = 0; c < kEncodedColumns; ++c) out[c] = acc[c];
    }
  });
}

/// Residual C (X - target) of values x; fills lin at x.
Eigen::MatrixXd VertexFitBatch::residual(Fit& w, const VertexFitExample& ex, const Eigen::MatrixXd& x) {
  reconstruct(w, x);
  const std::vector<Eigen::Matrix3d>& rotations = *ex.rotations;
  parallel_for(nf_, 2048, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) {
      const double* row = w.face_rows.data() + static_cast<long>(kEncodedColumns) * f;
      const double rv[9] = {row[0], row[1], row[2], 1, 1, 1, 0, 0, 0};
      FaceLinearisation& L = w.lin[f];
      L.RE = rotation_times_decoded(rotations[f], rv);
      L.S = symmetric_of(row + 3);
      L.Jr = right_jacobian(Eigen::Vector3d(row[0], row[1], row[2]));
      w.G[f] = L.RE * L.S;
    }
  });
  Eigen::MatrixXd r = rig_.stitch(w.G, *ex.transforms) - *ex.target;
  C_.apply(r);
  return r;
}

/// J: anchor values (#A by 9) -> centred vertex displacement (#V by 3); before the batch solve
/// (divergence of dG into b) and after it (centring y, in cgls_iteration).
void VertexFitBatch::jacobian_before(Fit& w, const Eigen::MatrixXd& dx, Eigen::MatrixXd& y) {
  reconstruct(w, dx);
  parallel_for(nf_, 2048, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) {
      const double* v = w.face_rows.data() + static_cast<long>(kEncodedColumns) * f;
      const FaceLinearisation& L = w.lin[f];
      w.G[f] = L.RE * (cross_matrix(L.Jr * Eigen::Vector3d(v[0], v[1], v[2])) * L.S + symmetric_of(v + 3));
    }
  });
  st_.divergence(w.G, w.b);
  solve_in_.push_back(&w.b);
  solve_out_.push_back(&y);
}

/// J^T: centred vertex values -> anchor values (#A by 9); the chain above read backwards, the
/// divergence adjoint fused into the per-face loop. Before the batch solve: centring y.
void VertexFitBatch::jacobian_t_before(Fit& w, const Eigen::MatrixXd& y) {
  w.yc = y;
  C_.apply(w.yc);
  solve_in_.push_back(&w.yc);
  solve_out_.push_back(&w.z);
}

void VertexFitBatch::jacobian_t_after(Fit& w, Eigen::MatrixXd& g) {
  const PoissonStitcher& st = st_;
  parallel_for(nf_, 2048, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) {
      const FaceLinearisation& L = w.lin[f];
      const Eigen::Matrix3d Z = L.RE.transpose() * st.divergence_adjoint_of_face(w.z, f);  // d/d(dA)
      // <Z, [w]x S> = <Z S^T, [w]x>: w's coefficients are the antisymmetric part of Z S^T.
      const Eigen::Matrix3d M = Z * L.S.transpose();
      const Eigen::Vector3d gw(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
      const Eigen::Vector3d gr = L.Jr.transpose() * gw;
      double* out = w.face_rows.data() + static_cast<long>(kEncodedColumns) * f;
      const double row[kEncodedColumns] = {
          gr(0), gr(1), gr(2), Z(0, 0), Z(1, 1), Z(2, 2), Z(0, 1) + Z(1, 0), Z(0, 2) + Z(2, 0), Z(1, 2) + Z(2, 1)};
      for (int c = 0; c < kEncodedColumns; ++c) out[c] = row[c];
    }
  });
  // g = U^T face_rows: per anchor, its faces in increasing order, as Eigen's sparse (row-major)
  // times dense product sums them (the same bytes), reading each face's 9 scalars at once.
  const int* ut_start = Ut_.outerIndexPtr();
  const int* ut_face = Ut_.innerIndexPtr();
  const double* ut_weight = Ut_.valuePtr();
  g.resize(A_, kEncodedColumns);
  parallel_for(A_, 64, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      double acc[kEncodedColumns] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      for (int k = ut_start[i]; k < ut_start[i + 1]; ++k) {
        const double wk = ut_weight[k];
        const double* v = w.face_rows.data() + static_cast<long>(kEncodedColumns) * ut_face[k];
        for (int c = 0; c < kEncodedColumns; ++c) acc[c] += wk * v[c];
      }
      for (int c = 0; c < kEncodedColumns; ++c) {
        double r = 0;  // Eigen's result: 0 + 1 * sum (keeps the sign of a zero the same)
        r += acc[c];
        g(i, c) = r;
      }
    }
  });
}

}  // namespace

VertexFitResult fit_anchor_values_to_vertices(const SkeletalDeformer& rig, const BoneTransforms& transforms,
                                              const std::vector<Eigen::Matrix3d>& rotations, const SparseWeights& bases,
                                              const Eigen::MatrixXd& start, const Eigen::MatrixXd& target,
                                              const VertexFitOptions& options) {
  return fit_anchor_values_to_vertices(rig, {{&transforms, &rotations, &start, &target}}, bases, options)[0];
}

std::vector<VertexFitResult> fit_anchor_values_to_vertices(const SkeletalDeformer& rig,
                                                           const std::vector<VertexFitExample>& examples,
                                                           const SparseWeights& bases,
                                                           const VertexFitOptions& options) {
  if (examples.empty()) return {};
  return VertexFitBatch(rig, examples, bases).run(options);
}

}  // namespace deform
