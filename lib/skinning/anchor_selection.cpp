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

AnchorSelection select_anchors(const Eigen::SparseMatrix<double>& L, const Eigen::MatrixXi& adj,
                               const std::vector<EncodedExample>& examples, int budget, double tolerance) {
  const int n = static_cast<int>(L.rows());
  const int D = static_cast<int>(examples.size());
  budget = std::clamp(budget, 1, n);
  AnchorSelection sel;
  std::vector<char> is_anchor(n, 0);
  auto add = [&](int f, double err, char kind) {
    is_anchor[f] = 1;
    sel.faces.push_back(f);
    sel.error.push_back(err);
    sel.kind.push_back(kind);
  };
  if (budget == n && !(tolerance > 0)) {  // every face: the uncompressed reference, nothing to choose
    for (int f = 0; f < n; ++f) add(f, 0.0, 's');
    return sel;
  }
  // Seeds: farthest-point sampling in hops; an unreachable face (another dual component) is farthest.
  const int seeds = std::min(budget, 16);
  std::vector<int> dist(n, std::numeric_limits<int>::max());
  int next = 0;
  for (;;) {
    add(next, 0.0, 's');
    bfs_update(adj, next, dist);
    const int far = static_cast<int>(std::max_element(dist.begin(), dist.end()) - dist.begin());
    const bool unreached = dist[far] == std::numeric_limits<int>::max();
    if (!unreached && static_cast<int>(sel.faces.size()) >= seeds) break;
    if (dist[far] == 0) break;  // every face is a seed
    next = far;
  }
  // Columns per example: rotation (3) in both phases, skew (6) added in the second, so that the
  // second phase's error covers all 9 scalars (the measure a tolerance bounds).
  Eigen::MatrixXd rot(n, 3 * D), all(n, 9 * D);
  for (int j = 0; j < D; ++j) {
    rot.middleCols(j * 3, 3) = examples[j].values.middleCols(kEncodedRotation, 3);
    all.middleCols(j * 9, 9) = examples[j].values;
  }
  // Denominators of relative_field_error: the examples' distance from the rest pose (identity).
  const Eigen::Matrix<double, 1, 9> id = identity_encoding();
  double rot_den = 0, all_den = 0;
  for (int f = 0; f < n; ++f)
    for (int j = 0; j < D; ++j) {
      const Eigen::Matrix<double, 1, 9> d = examples[j].values.row(f) - id;
      rot_den += squared_field_norm(d.data(), 0, 3);
      all_den += squared_field_norm(d.data(), 0, kEncodedColumns);
    }
  const int rotation_target = std::max(static_cast<int>(sel.faces.size()), (budget + static_cast<int>(sel.faces.size())) / 2);
  std::vector<int> stamp(n, -1);
  std::vector<double> err(n), sq(n);
  for (int phase = 0; phase < 2; ++phase) {
    const Eigen::MatrixXd& full = phase == 0 ? rot : all;
    const int width = phase == 0 ? 3 : 9;
    const int target = phase == 0 ? rotation_target : budget;
    const double den = phase == 0 ? rot_den : all_den;
    for (;;) {
      const bool more = static_cast<int>(sel.faces.size()) < target;
      Eigen::MatrixXd anchor_values(sel.faces.size(), full.cols());
      for (size_t i = 0; i < sel.faces.size(); ++i) anchor_values.row(static_cast<Eigen::Index>(i)) = full.row(sel.faces[i]);
      const DualSystem sys(L, sel.faces);
      ++sel.rounds;
      const Eigen::MatrixXd rec = sys.interpolate(sel.faces, anchor_values);
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R = rec, T = full;
      parallel_for(n, 2048, [&](long b, long e) {
        for (long f = b; f < e; ++f) {
          double worst = 0, s = 0;
          if (!is_anchor[f])
            for (int j = 0; j < D; ++j) {
              const double* a = R.row(f).data() + j * width;
              const double* t = T.row(f).data() + j * width;
              // The phase ranks faces by its own part: rotation angle, then the skew's Frobenius norm.
              worst = std::max(worst, phase == 0 ? rotation_angle_between(a, t) : skew_distance(a + 3, t + 3));
              double diff[9];
              for (int c = 0; c < width; ++c) diff[c] = a[c] - t[c];
              s += squared_field_norm(diff, 0, width);
            }
          err[f] = worst;
          sq[f] = s;
        }
      });
      // Summed in face order, not per thread: the same error for any thread count.
      double num = 0;
      for (int f = 0; f < n; ++f) num += sq[f];
      const double relative = den > 0 ? std::sqrt(num / den) : 0.0;
      const double max_err = *std::max_element(err.begin(), err.end());
      (phase == 0 ? sel.final_rotation_error : sel.final_skew_error) = max_err;
      if (phase == 1) sel.field_error = relative;
      const bool tolerance_met = tolerance > 0 && relative <= tolerance;
      if (phase == 1) sel.tolerance_met = tolerance_met;
      if (!more || max_err == 0 || tolerance_met) break;
      const int have = static_cast<int>(sel.faces.size());
      const int batch = std::min(target - have, std::max(1, have / 2));
      const int radius = std::max(1, static_cast<int>(0.5 * std::sqrt(double(n) / (have + batch))));
      std::vector<int> order(n);
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return err[a] > err[b]; });
      const int round = sel.rounds;
      int added = 0;
      for (int f : order) {
        if (added == batch || err[f] == 0) break;
        if (is_anchor[f] || stamp[f] == round) continue;
        add(f, err[f], phase == 0 ? 'r' : 'k');
        mark_within(adj, f, radius, stamp, round);
        ++added;
      }
    }
  }
  return sel;
}

SparseWeights harmonic_bases(const Eigen::SparseMatrix<double>& L, const std::vector<int>& anchors, double cutoff,
                             int max_entries) {
  const int n = static_cast<int>(L.rows());
  const int A = static_cast<int>(anchors.size());
  const DualSystem sys(L, anchors);
  const int nfree = static_cast<int>(sys.free_face.size());
  // Each anchor's own entry (i, 1), by face: the anchors are not free faces.
  std::vector<int> own_start(n + 1, 0), own(A);
  for (int i = 0; i < A; ++i) ++own_start[anchors[i] + 1];
  for (int f = 0; f < n; ++f) own_start[f + 1] += own_start[f];
  {
    std::vector<int> fill(own_start.begin(), own_start.end() - 1);
    for (int i = 0; i < A; ++i) own[fill[anchors[i]]++] = i;
  }
  // The free faces' entries above 1e-6, solved 32 anchors at a time; per block compressed by free
  // face (columns in increasing order within a face), not one vector per face and block: those
  // small vectors and their merge, with fresh dense blocks per task, were most of this function.
  constexpr int block = 32;
  const int blocks = nfree > 0 ? (A + block - 1) / block : 0;
  struct BlockEntries {
    std::vector<int> start;  // nfree+1
    std::vector<int> anchor;
    std::vector<double> value;
  };
  std::vector<BlockEntries> parts(blocks);
  // The factor of L_ff as plain arrays, so that one sweep solves a whole block (Eigen's solve walks
  // the factor once per column and permutes a column-major block in place): the same operations per
  // column as SimplicialLDLT::solve (ldlt_substitute.hpp), so the same values. Eigen skips a column's
  // update where the pivot value is zero; that changes the sign of zeros only, and zeros are dropped.
  std::vector<int> perm, lcol, lrow;
  std::vector<double> lval, dinv;
  if (blocks > 0) {
    const auto& Lm = sys.ldlt.matrixL().nestedExpression();  // unit lower, diagonal in D
    perm.assign(sys.ldlt.permutationP().indices().data(), sys.ldlt.permutationP().indices().data() + nfree);
    lcol.assign(1, 0);
    for (int j = 0; j < nfree; ++j) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(Lm, j); it; ++it)
        if (it.index() > j) lrow.push_back(static_cast<int>(it.index())), lval.push_back(it.value());
      lcol.push_back(static_cast<int>(lrow.size()));
    }
    dinv.resize(nfree);
    for (int j = 0; j < nfree; ++j) dinv[j] = 1.0 / sys.ldlt.vectorD()(j);
  }
  const int lanes = std::max(1, std::min(thread_count(), blocks));
  parallel_tasks(blocks > 0 ? lanes : 0, [&](long lane) {
    std::vector<double> Y;  // nfree by `block`, row-interleaved and permuted; reused by this lane's blocks
    for (long b = lane; b < blocks; b += lanes) {
      const int first = static_cast<int>(b) * block, count = std::min(block, A - first);
      // Right-hand side -(L_fa restricted to the block's columns) (the zero terms of the product
      // -(L_fa.middleCols * I) change no nonzero value); unused columns of the last block stay 0.
      Y.assign(static_cast<size_t>(nfree) * block, 0.0);
      for (int c = 0; c < count; ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(sys.Lfa, first + c); it; ++it)
          Y[static_cast<size_t>(block) * perm[it.row()] + c] = -it.value();
      ldlt_substitute<block>(nfree, lcol.data(), lrow.data(), lval.data(), dinv.data(), Y.data());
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
  return w;
}

}  // namespace deform
