#include "skinning/anchor_selection.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/dirichlet_reduction.hpp"
#include "skinning/ldlt_substitute.hpp"

namespace deform {

Eigen::MatrixXi dual_adjacency(const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> edges;  // (a<b) -> (face, corner)
  for (int f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, (c + 1) % 3), b = F(f, (c + 2) % 3);
      edges[{std::min(a, b), std::max(a, b)}].push_back({f, c});
    }
  Eigen::MatrixXi adj = Eigen::MatrixXi::Constant(F.rows(), 3, -1);
  for (const auto& e : edges)
    if (e.second.size() == 2) {
      adj(e.second[0].first, e.second[0].second) = e.second[1].first;
      adj(e.second[1].first, e.second[1].second) = e.second[0].first;
    }
  return adj;
}

Eigen::SparseMatrix<double> dual_uniform_laplacian(const Eigen::MatrixXi& F) {
  const Eigen::MatrixXi adj = dual_adjacency(F);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(F.rows() * 4);
  for (int f = 0; f < F.rows(); ++f) {
    int deg = 0;
    for (int c = 0; c < 3; ++c)
      if (adj(f, c) >= 0) t.emplace_back(f, adj(f, c), -1.0), ++deg;
    t.emplace_back(f, f, double(deg));
  }
  Eigen::SparseMatrix<double> L(F.rows(), F.rows());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

namespace {

/// The reduced system of eq. 2.5 for one anchor set, factored once for many right-hand sides.
struct DualSystem {
  std::vector<int> free_index;  // #F: index among free faces, -1 for anchors
  std::vector<int> free_face;
  Eigen::SparseMatrix<double> Lfa;  // free by #A (anchor order)
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;

  DualSystem(const Eigen::SparseMatrix<double>& L, const std::vector<int>& anchors) {
    DirichletSplit split = dirichlet_split(static_cast<int>(L.rows()), anchors);
    DirichletBlocks blocks = dirichlet_blocks(L, split);
    free_index = std::move(split.free_index);
    free_face = std::move(split.free);
    Lfa = std::move(blocks.Lfp);
    if (!free_face.empty()) {
      ldlt.compute(blocks.Lff);
      if (ldlt.info() != Eigen::Success)
        throw RuntimeFailure("anchors: the dual-graph Laplace system is singular (a part of the mesh without anchor)");
    }
  }

  /// #F by c: anchors keep their values, free faces solve eq. 2.5.
  Eigen::MatrixXd interpolate(const std::vector<int>& anchors, const Eigen::MatrixXd& values) const {
    Eigen::MatrixXd out(free_index.size(), values.cols());
    for (size_t i = 0; i < anchors.size(); ++i) out.row(anchors[i]) = values.row(static_cast<Eigen::Index>(i));
    if (free_face.empty()) return out;
    const Eigen::MatrixXd x = ldlt.solve(-(Lfa * values));
    for (size_t i = 0; i < free_face.size(); ++i) out.row(free_face[i]) = x.row(static_cast<Eigen::Index>(i));
    return out;
  }
};

/// Lower `dist` to the hop distance from `source` (BFS); INT_MAX stays where unreachable.
void bfs_update(const Eigen::MatrixXi& adj, int source, std::vector<int>& dist) {
  std::queue<int> q;
  dist[source] = 0;
  q.push(source);
  while (!q.empty()) {
    const int f = q.front();
    q.pop();
    for (int c = 0; c < 3; ++c) {
      const int g = adj(f, c);
      if (g >= 0 && dist[g] > dist[f] + 1) dist[g] = dist[f] + 1, q.push(g);
    }
  }
}

/// Faces within `radius` hops of `source` are marked (limited BFS).
void mark_within(const Eigen::MatrixXi& adj, int source, int radius, std::vector<int>& stamp, int round) {
  std::vector<int> frontier{source}, next;
  stamp[source] = round;
  for (int d = 0; d < radius && !frontier.empty(); ++d) {
    next.clear();
    for (int f : frontier)
      for (int c = 0; c < 3; ++c) {
        const int g = adj(f, c);
        if (g >= 0 && stamp[g] != round) stamp[g] = round, next.push_back(g);
      }
    frontier.swap(next);
  }
}

double rotation_angle_between(const double* a, const double* b) {
  auto quat = [](const double* v) {
    const Eigen::Vector3d r(v[0], v[1], v[2]);
    const double t = r.norm();
    return t > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(t, r / t)) : Eigen::Quaterniond::Identity();
  };
  return quat(a).angularDistance(quat(b));
}

double skew_distance(const double* a, const double* b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  for (int i = 3; i < 6; ++i) s += 2 * (a[i] - b[i]) * (a[i] - b[i]);  // off-diagonals appear twice in S
  return std::sqrt(s);
}

}  // namespace

Eigen::MatrixXd harmonic_interpolation(const Eigen::SparseMatrix<double>& L, const std::vector<int>& anchors,
                                       const Eigen::MatrixXd& values) {
  return DualSystem(L, anchors).interpolate(anchors, values);
}

namespace {
/// |d|^2 of one face's scalars from `first` (an encoded column) on: S's off-diagonals count twice.
double squared_field_norm(const double* d, int first, int width) {
  double s = 0;
  for (int c = 0; c < width; ++c) s += (first + c >= kEncodedSkew + 3 ? 2.0 : 1.0) * d[c] * d[c];
  return s;
}
}  // namespace

double relative_field_error(const std::vector<EncodedExample>& truth, const std::vector<Eigen::MatrixXd>& rec) {
  const Eigen::Matrix<double, 1, 9> id = identity_encoding();
  double num = 0, den = 0;
  for (size_t j = 0; j < truth.size(); ++j)
    for (Eigen::Index f = 0; f < truth[j].values.rows(); ++f) {
      const Eigen::Matrix<double, 1, 9> e = rec[j].row(f) - truth[j].values.row(f), d = truth[j].values.row(f) - id;
      num += squared_field_norm(e.data(), 0, kEncodedColumns);
      den += squared_field_norm(d.data(), 0, kEncodedColumns);
    }
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

Eigen::MatrixXd reconstruct_from_bases(const SparseWeights& u, const Eigen::MatrixXd& values) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(u.rows(), values.cols());
  for (int m = 0; m < u.rows(); ++m)
    for (int e = u.offset[m]; e < u.offset[m + 1]; ++e) out.row(m) += u.weight[e] * values.row(u.bone[e]);
  return out;
}

namespace {

/// The greedy selection of select_anchors: seeds by farthest-point sampling, then two phases
/// (rotation, then all 9 scalars) that each add the worst-reconstructed faces in batches until
/// the phase's budget, a zero error or the tolerance stops them.
class AnchorSelector {
 public:
  AnchorSelector(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXi& adj,
                 const std::vector<EncodedExample>& examples, int budget, double tolerance)
      : L_(L),
        adj_(adj),
        examples_(examples),
        n_(static_cast<int>(L.rows())),
        D_(static_cast<int>(examples.size())),
        budget_(std::clamp(budget, 1, n_)),
        tolerance_(tolerance),
        is_anchor_(n_, 0) {}

  AnchorSelection run() {
    if (budget_ == n_ && !(tolerance_ > 0)) {  // every face: the uncompressed reference, nothing to choose
      for (int f = 0; f < n_; ++f) add(f, 0.0, 's');
      return sel_;
    }
    add_seeds();
    example_columns();
    rotation_target_ =
        std::max(static_cast<int>(sel_.faces.size()), (budget_ + static_cast<int>(sel_.faces.size())) / 2);
    stamp_.assign(n_, -1);
    err_.resize(n_);
    sq_.resize(n_);
    for (int phase = 0; phase < 2; ++phase) run_phase(phase);
    return sel_;
  }

 private:
  void add(int f, double err, char kind) {
    is_anchor_[f] = 1;
    sel_.faces.push_back(f);
    sel_.error.push_back(err);
    sel_.kind.push_back(kind);
  }

  /// Seeds: farthest-point sampling in hops; an unreachable face (another dual component) is farthest.
  void add_seeds() {
    const int seeds = std::min(budget_, 16);
    std::vector<int> dist(n_, std::numeric_limits<int>::max());
    int next = 0;
    for (;;) {
      add(next, 0.0, 's');
      bfs_update(adj_, next, dist);
      const int far = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
      const bool unreached = dist[far] == std::numeric_limits<int>::max();
      if (!unreached && static_cast<int>(sel_.faces.size()) >= seeds) break;
      if (dist[far] == 0) break;  // every face is a seed
      next = far;
    }
  }

  /// Columns per example: rotation (3) in both phases, skew (6) added in the second, so that the
  /// second phase's error covers all 9 scalars (the measure a tolerance bounds). And the
  /// denominators of relative_field_error: the examples' distance from the rest pose (identity).
  void example_columns() {
    rot_.resize(n_, 3 * D_);
    all_.resize(n_, 9 * D_);
    for (int j = 0; j < D_; ++j) {
      rot_.middleCols(j * 3, 3) = examples_[j].values.middleCols(kEncodedRotation, 3);
      all_.middleCols(j * 9, 9) = examples_[j].values;
    }
    const Eigen::Matrix<double, 1, 9> id = identity_encoding();
    for (int f = 0; f < n_; ++f)
      for (int j = 0; j < D_; ++j) {
        const Eigen::Matrix<double, 1, 9> d = examples_[j].values.row(f) - id;
        rot_den_ += squared_field_norm(d.data(), 0, 3);
        all_den_ += squared_field_norm(d.data(), 0, kEncodedColumns);
      }
  }

  void run_phase(int phase) {
    const Eigen::MatrixXd& full = phase == 0 ? rot_ : all_;
    const int width = phase == 0 ? 3 : 9;
    const int target = phase == 0 ? rotation_target_ : budget_;
    const double den = phase == 0 ? rot_den_ : all_den_;
    for (;;) {
      const bool more = static_cast<int>(sel_.faces.size()) < target;
      const double num = measure_round(phase, full, width);
      const double relative = den > 0 ? std::sqrt(num / den) : 0.0;
      const double max_err = *std::max_element(err_.begin(), err_.end());
      (phase == 0 ? sel_.final_rotation_error : sel_.final_skew_error) = max_err;
      if (phase == 1) sel_.field_error = relative;
      const bool tolerance_met = tolerance_ > 0 && relative <= tolerance_;
      if (phase == 1) sel_.tolerance_met = tolerance_met;
      if (!more || max_err == 0 || tolerance_met) break;
      add_batch(phase, target);
    }
  }

  /// One round: interpolate the anchors' values (eq. 2.5), each face's worst error over the
  /// examples into err_ (rotation angle, then the skew's Frobenius norm) and its squared field
  /// error into sq_; returns their sum, in face order (the same for any thread count).
  double measure_round(int phase, const Eigen::MatrixXd& full, int width) {
    Eigen::MatrixXd anchor_values(sel_.faces.size(), full.cols());
    for (size_t i = 0; i < sel_.faces.size(); ++i)
      anchor_values.row(static_cast<Eigen::Index>(i)) = full.row(sel_.faces[i]);
    const DualSystem sys(L_, sel_.faces);
    ++sel_.rounds;
    const Eigen::MatrixXd rec = sys.interpolate(sel_.faces, anchor_values);
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R = rec, T = full;
    parallel_for(n_, 2048, [&](long b, long e) {
      for (long f = b; f < e; ++f) {
        double worst = 0, s = 0;
        if (!is_anchor_[f])
          for (int j = 0; j < D_; ++j) {
            const double* a = R.row(f).data() + j * width;
            const double* t = T.row(f).data() + j * width;
            // The phase ranks faces by its own part: rotation angle, then the skew's Frobenius norm.
            worst = std::max(worst, phase == 0 ? rotation_angle_between(a, t) : skew_distance(a + 3, t + 3));
            double diff[9];
            for (int c = 0; c < width; ++c) diff[c] = a[c] - t[c];
            s += squared_field_norm(diff, 0, width);
          }
        err_[f] = worst;
        sq_[f] = s;
      }
    });
    double num = 0;
    for (int f = 0; f < n_; ++f) num += sq_[f];
    return num;
  }

  /// Adds up to half as many anchors as there are, worst error first, none within `radius` hops
  /// of another one added in this round.
  void add_batch(int phase, int target) {
    const int have = static_cast<int>(sel_.faces.size());
    const int batch = std::min(target - have, std::max(1, have / 2));
    const int radius = std::max(1, static_cast<int>(0.5 * std::sqrt(double(n_) / (have + batch))));
    std::vector<int> order(n_);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return err_[a] > err_[b]; });
    const int round = sel_.rounds;
    int added = 0;
    for (int f : order) {
      if (added == batch || err_[f] == 0) break;
      if (is_anchor_[f] || stamp_[f] == round) continue;
      add(f, err_[f], phase == 0 ? 'r' : 'k');
      mark_within(adj_, f, radius, stamp_, round);
      ++added;
    }
  }

  const Eigen::SparseMatrix<double>& L_;
  const Eigen::MatrixXi& adj_;
  const std::vector<EncodedExample>& examples_;
  const int n_, D_, budget_;
  const double tolerance_;
  AnchorSelection sel_;
  std::vector<char> is_anchor_;
  Eigen::MatrixXd rot_, all_;  // #F by 3D and #F by 9D: the examples' columns of each phase
  double rot_den_ = 0, all_den_ = 0;
  int rotation_target_ = 0;
  std::vector<int> stamp_;
  std::vector<double> err_, sq_;
};

}  // namespace

AnchorSelection select_anchors(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXi& adj,
                               const std::vector<EncodedExample>& examples, int budget, double tolerance) {
  return AnchorSelector(L, adj, examples, budget, tolerance).run();
}

namespace {

/// The factor of L_ff as plain arrays, so that one sweep solves a whole block (Eigen's solve walks
/// the factor once per column and permutes a column-major block in place): the same operations per
/// column as SimplicialLDLT::solve (ldlt_substitute.hpp), so the same values. Eigen skips a column's
/// update where the pivot value is zero; that changes the sign of zeros only, and zeros are dropped.
struct PlainFactor {
  std::vector<int> perm, lcol, lrow;
  std::vector<double> lval, dinv;
};

PlainFactor plain_factor(const DualSystem& sys) {
  const int nfree = static_cast<int>(sys.free_face.size());
  PlainFactor p;
  const auto& Lm = sys.ldlt.matrixL().nestedExpression();  // unit lower, diagonal in D
  p.perm.assign(sys.ldlt.permutationP().indices().data(), sys.ldlt.permutationP().indices().data() + nfree);
  p.lcol.assign(1, 0);
  for (int j = 0; j < nfree; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(Lm, j); it; ++it)
      if (it.index() > j) p.lrow.push_back(static_cast<int>(it.index())), p.lval.push_back(it.value());
    p.lcol.push_back(static_cast<int>(p.lrow.size()));
  }
  p.dinv.resize(nfree);
  for (int j = 0; j < nfree; ++j) p.dinv[j] = 1.0 / sys.ldlt.vectorD()(j);
  return p;
}

/// One block of anchors' basis entries above 1e-6, compressed by free face (columns in increasing
/// order within a face).
struct BlockEntries {
  std::vector<int> start;  // nfree+1
  std::vector<int> anchor;
  std::vector<double> value;
};

constexpr int kBasisBlock = 32;

/// The free faces' entries of every basis u_i (eq. 2.5 with anchor i at 1, the others at 0),
/// solved kBasisBlock anchors at a time; per block compressed by free face, not one vector per face
/// and block: those small vectors and their merge, with fresh dense blocks per task, were most of
/// harmonic_bases.
std::vector<BlockEntries> free_face_entries(const DualSystem& sys, int A) {
  constexpr int block = kBasisBlock;
  const int nfree = static_cast<int>(sys.free_face.size());
  const int blocks = nfree > 0 ? (A + block - 1) / block : 0;
  std::vector<BlockEntries> parts(blocks);
  if (blocks == 0) return parts;
  const PlainFactor pf = plain_factor(sys);
  const std::vector<int>& perm = pf.perm;
  const int lanes = std::max(1, std::min(thread_count(), blocks));
  parallel_tasks(lanes, [&](long lane) {
    std::vector<double> Y;  // nfree by `block`, row-interleaved and permuted; reused by this lane's blocks
    for (long b = lane; b < blocks; b += lanes) {
      const int first = static_cast<int>(b) * block, count = std::min(block, A - first);
      // Right-hand side -(L_fa restricted to the block's columns) (the zero terms of the product
      // -(L_fa.middleCols * I) change no nonzero value); unused columns of the last block stay 0.
      Y.assign(static_cast<size_t>(nfree) * block, 0.0);
      for (int c = 0; c < count; ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(sys.Lfa, first + c); it; ++it)
          Y[static_cast<size_t>(block) * perm[it.row()] + c] = -it.value();
      ldlt_substitute<block>(nfree, pf.lcol.data(), pf.lrow.data(), pf.lval.data(), pf.dinv.data(), Y.data());
      BlockEntries& part = parts[b];
      part.start.resize(nfree + 1);
      for (int r = 0; r < nfree; ++r) {
        part.start[r] = static_cast<int>(part.anchor.size());
        const double* u = Y.data() + static_cast<size_t>(block) * perm[r];
        for (int c = 0; c < count; ++c)
          if (u[c] > 1e-6) part.anchor.push_back(first + c), part.value.push_back(u[c]);
      }
      part.start[nfree] = static_cast<int>(part.anchor.size());
    }
  });
  return parts;
}

/// One face's entries sorted by decreasing value, truncated (cutoff, max_entries) and rescaled to
/// sum 1, appended to w.
void append_truncated_row(std::vector<std::pair<int, double>>& row, double cutoff, int max_entries, SparseWeights& w) {
  std::stable_sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  double total = 0;
  for (const auto& e : row) total += e.second;
  size_t keep = row.size();
  if (cutoff < 1) {
    double s = 0;
    for (keep = 0; keep < row.size();) {
      s += row[keep].second;
      ++keep;
      if (s >= cutoff * total) break;
    }
  }
  if (max_entries > 0) keep = std::min(keep, static_cast<size_t>(max_entries));
  double kept = 0;
  for (size_t i = 0; i < keep; ++i) kept += row[i].second;
  for (size_t i = 0; i < keep; ++i) {
    w.bone.push_back(row[i].first);
    w.weight.push_back(row[i].second / kept);  // rescale to sum 1 (partition of unity)
  }
  w.offset.push_back(static_cast<int>(w.bone.size()));
}

}  // namespace

SparseWeights harmonic_bases(const Eigen::SparseMatrix<double>& L, const std::vector<int>& anchors, double cutoff,
                             int max_entries) {
  const int n = static_cast<int>(L.rows());
  const int A = static_cast<int>(anchors.size());
  const DualSystem sys(L, anchors);
  // Each anchor's own entry (i, 1), by face: the anchors are not free faces.
  std::vector<int> own_start(n + 1, 0), own(A);
  for (int i = 0; i < A; ++i) ++own_start[anchors[i] + 1];
  for (int f = 0; f < n; ++f) own_start[f + 1] += own_start[f];
  {
    std::vector<int> fill(own_start.begin(), own_start.end() - 1);
    for (int i = 0; i < A; ++i) own[fill[anchors[i]]++] = i;
  }
  const std::vector<BlockEntries> parts = free_face_entries(sys, A);
  SparseWeights w;
  w.offset.assign(1, 0);
  std::vector<std::pair<int, double>> row;  // one face's entries: own, then the blocks in order
  for (int f = 0; f < n; ++f) {
    row.clear();
    for (int k = own_start[f]; k < own_start[f + 1]; ++k) row.push_back({own[k], 1.0});
    const int r = sys.free_index[f];
    if (r >= 0)
      for (const BlockEntries& part : parts)
        for (int k = part.start[r]; k < part.start[r + 1]; ++k) row.push_back({part.anchor[k], part.value[k]});
    append_truncated_row(row, cutoff, max_entries, w);
  }
  return w;
}

}  // namespace deform
