// The context method's building blocks (thesis 2.3.3-2.5): polar decomposition, example encoding,
// WPSD weights with the linear term, dual-graph anchors and harmonic bases. Oracles: the defining
// identities (QS = T, interpolation at the examples, partition of unity), closed-form encodings of
// rigid and uniformly scaled examples, and a direct solve of eq. 2.5 against the precomputed bases.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <set>

#include "core/error.hpp"
#include "skinning/anchor_selection.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/wpsd.hpp"
#include "synthetic.hpp"

using namespace deform;

TEST_CASE("polar decomposition: T = Q S, Q a rotation, S symmetric positive; inverted faces refused") {
  Eigen::Matrix3d T;
  T << 1.2, 0.3, -0.1, 0.05, 0.9, 0.4, -0.2, 0.1, 1.1;
  for (double squash : {1.0, 1e-6}) {  // the second is nearly singular (a flattened face)
    Eigen::Matrix3d Tm = T;
    Tm.col(2) *= squash;
    Eigen::Matrix3d Q, S;
    REQUIRE(polar_decomposition(Tm, Q, S));
    CHECK((Q * S - Tm).norm() < 1e-12);
    CHECK((Q.transpose() * Q - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(Q.determinant() == Approx(1.0));
    CHECK((S - S.transpose()).norm() < 1e-15);
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().minCoeff() > 0);
  }
  Eigen::Matrix3d mirror = T;
  mirror.col(0) *= -1;
  Eigen::Matrix3d Q, S;
  CHECK_FALSE(polar_decomposition(mirror, Q, S));
}

TEST_CASE("encoding: a rigidly rotated example under the same face rotations is the identity; a uniform scale is S = sI") {
  const TriMesh m = test::jittered_grid(6, 5, 0.4);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixXd rotated = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(1, -2, 0.5);
  const std::vector<Eigen::Matrix3d> rots(m.F.rows(), R);
  const EncodedExample e = encode_example(m.V, rotated, m.F, rots, "rotated");
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) CHECK((e.values.row(f) - identity_encoding()).norm() < 1e-12);
  const std::vector<Eigen::Matrix3d> none(m.F.rows(), Eigen::Matrix3d::Identity());
  const EncodedExample s = encode_example(m.V, 1.5 * m.V, m.F, none, "scaled");
  Eigen::Matrix<double, 1, 9> want;
  want << 0, 0, 0, 1.5, 1.5, 1.5, 0, 0, 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) CHECK((s.values.row(f) - want).norm() < 1e-12);
  // decode_transform inverts the encoding: A = R^T T.
  const Eigen::Matrix<double, 1, 9> row = s.values.row(3);
  const Eigen::Matrix3d A = decode_transform(row.data());
  CHECK((A - 1.5 * Eigen::Matrix3d::Identity()).norm() < 1e-12);
}

TEST_CASE("encoding refuses degenerate example faces, naming the face") {
  const TriMesh m = test::grid_mesh(3, 3);
  const std::vector<Eigen::Matrix3d> none(m.F.rows(), Eigen::Matrix3d::Identity());
  Eigen::MatrixXd flat = m.V;
  flat.row(m.F(4, 1)) = flat.row(m.F(4, 0));  // collapse an edge of face 4 (and its neighbours)
  CHECK_THROWS_WITH(encode_example(m.V, flat, m.F, none, "eg.obj"), Catch::Contains("eg.obj") && Catch::Contains("degenerate"));
}

namespace {
Eigen::MatrixXd pose_of(int bones, int bone, const Eigen::Vector3d& r) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(bones, 3);
  p.row(bone) = r.transpose();
  return p;
}
}  // namespace

TEST_CASE("WPSD: weights interpolate the examples, sum to 1, and extrapolate linearly beyond them") {
  const int B = 3;
  Eigen::MatrixXd omega(4, B);
  omega << 0.7, 0.2, 0.1,  //
      0.1, 0.8, 0.1,       //
      0.3, 0.3, 0.4,       //
      1.0, 0.0, 0.0;       // feels bone 0 only
  // Two examples on different bones, one mixing both.
  std::vector<Eigen::MatrixXd> ex = {pose_of(B, 0, {0, 0, 1.0}), pose_of(B, 1, {0.5, 0, 0})};
  ex.push_back(ex[0] + pose_of(B, 2, {0, 0.8, 0}));
  Eigen::MatrixXd poses(3, 3 * B);
  for (int j = 0; j < 3; ++j) poses.row(j) = pose_row(ex[j]);
  const WpsdModel m = wpsd_model(omega, poses);
  for (int j = 0; j < 3; ++j) {
    const Eigen::MatrixXd a = wpsd_weights(m, ex[j]);
    for (int r = 0; r < 3; ++r) {
      INFO("example " << j << " element " << r);
      for (int c = 0; c <= 3; ++c) CHECK(a(r, c) == Approx(c == j + 1 ? 1.0 : 0.0).margin(1e-9));
    }
  }
  // The rest pose is example 0.
  const Eigen::MatrixXd a0 = wpsd_weights(m, Eigen::MatrixXd::Zero(B, 3));
  for (int r = 0; r < 3; ++r) CHECK(a0(r, 0) == Approx(1.0).margin(1e-9));
  // Element 3 sees bone 0 only, where example 2 equals the rest pose: they share the weight.
  CHECK(a0(3, 0) == Approx(0.5).margin(1e-9));
  CHECK(a0(3, 2) == Approx(0.5).margin(1e-9));
  // Element 3 sees bone 0 only: examples 1 and 3 look identical to it and share their weight.
  const Eigen::MatrixXd a = wpsd_weights(m, ex[0]);
  CHECK(a(3, 1) + a(3, 3) == Approx(1.0).margin(1e-9));
  CHECK(a(3, 1) == Approx(a(3, 3)).margin(1e-9));
  // Sum to one anywhere.
  const Eigen::MatrixXd far = pose_of(B, 0, {0.3, -0.2, 2.5}) + pose_of(B, 1, {0.1, 0.9, 0});
  CHECK((wpsd_weights(m, far).rowwise().sum().array() - 1).abs().maxCoeff() < 1e-12);
  // One example at 180 degrees about z; twice that pose gets weight 2 (Sloan's linear term).
  Eigen::MatrixXd one(1, 3 * B);
  one.row(0) = pose_row(pose_of(B, 0, {0, 0, M_PI}));
  const WpsdModel m1 = wpsd_model(omega, one);
  const Eigen::MatrixXd a2 = wpsd_weights(m1, pose_of(B, 0, {0, 0, 2 * M_PI}));
  for (int r = 0; r < 4; ++r) {
    CHECK(a2(r, 1) == Approx(2.0).margin(1e-9));
    CHECK(a2(r, 0) == Approx(-1.0).margin(1e-9));
  }
}

TEST_CASE("WPSD: collinear example poses (one joint at several angles) still interpolate, via the RBF term") {
  const int B = 2;
  Eigen::MatrixXd omega(2, B);
  omega << 0.5, 0.5, 0.9, 0.1;
  Eigen::MatrixXd poses(2, 3 * B);
  poses.row(0) = pose_row(pose_of(B, 1, {0, 0, 0.5}));
  poses.row(1) = pose_row(pose_of(B, 1, {0, 0, 1.0}));
  const WpsdModel m = wpsd_model(omega, poses);
  for (int j = 0; j < 2; ++j) {
    const Eigen::MatrixXd a = wpsd_weights(m, pose_of(B, 1, {0, 0, 0.5 * (j + 1)}));
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) CHECK(a(r, c) == Approx(c == j + 1 ? 1.0 : 0.0).margin(1e-7));
  }
  // Beyond the last example the linear term keeps growing the last example's share.
  const Eigen::MatrixXd beyond = wpsd_weights(m, pose_of(B, 1, {0, 0, 2.0}));
  CHECK(beyond(0, 2) > 1.0);
  CHECK(beyond.row(0).sum() == Approx(1.0));
}

TEST_CASE("dual uniform Laplacian: neighbours across edges, rows sum to zero") {
  const TriMesh m = test::grid_mesh(4, 3);
  const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(m.F);
  CHECK(L.rows() == m.F.rows());
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.F.rows());
  CHECK((L * ones).cwiseAbs().maxCoeff() == 0);
  const Eigen::MatrixXi adj = dual_adjacency(m.F);
  int interior_edges = 0;
  for (Eigen::Index f = 0; f < adj.rows(); ++f)
    for (int c = 0; c < 3; ++c) interior_edges += adj(f, c) >= 0;
  // A 4x3 grid has 3*4+4*3 + 12 diagonals = 17 + 12 interior edges, each seen from both sides.
  CHECK(interior_edges == 2 * (3 * 3 + 4 * 2 + 12));
}

TEST_CASE("harmonic bases: delta at anchors, partition of unity, and the same field as solving eq. 2.5") {
  const TriMesh m = test::jittered_grid(12, 10, 0.3);
  const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(m.F);
  const std::vector<int> anchors = {0, 37, 101, 150, 199, 239};
  const SparseWeights u = harmonic_bases(L, anchors, 1.0);
  REQUIRE(u.rows() == m.F.rows());
  for (int f = 0; f < u.rows(); ++f) {
    double s = 0;
    for (int e = u.offset[f]; e < u.offset[f + 1]; ++e) {
      s += u.weight[e];
      CHECK(u.weight[e] > 0);
    }
    CHECK(s == Approx(1.0).margin(1e-12));
  }
  for (size_t i = 0; i < anchors.size(); ++i) {
    REQUIRE(u.count(anchors[i]) == 1);
    CHECK(u.bone[u.offset[anchors[i]]] == static_cast<int>(i));
  }
  Eigen::MatrixXd d(anchors.size(), 2);
  d << 1, 0, -2, 3, 0.5, 0.5, 4, -1, 2, 2, -3, 1;
  const Eigen::MatrixXd direct = harmonic_interpolation(L, anchors, d);
  const Eigen::MatrixXd U = u.dense(static_cast<int>(anchors.size()));
  CHECK((U * d - direct).cwiseAbs().maxCoeff() < 1e-4);  // the bases drop entries below 1e-6
  // Truncation keeps fewer entries per face and stays a partition of unity.
  const SparseWeights t = harmonic_bases(L, anchors, 0.9);
  CHECK(t.weight.size() < u.weight.size());
  CHECK((t.dense(static_cast<int>(anchors.size())).rowwise().sum().array() - 1).abs().maxCoeff() < 1e-12);
}

TEST_CASE("greedy anchors: distinct faces, budget met, error falls with the budget, all faces = exact") {
  const TriMesh m = test::jittered_grid(20, 16, 0.3);
  const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(m.F);
  const Eigen::MatrixXi adj = dual_adjacency(m.F);
  // A smooth example with a local bump of rotation and skew.
  EncodedExample e;
  e.values.resize(m.F.rows(), 9);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3;
    const double g = std::exp(-((c - Eigen::RowVector3d(0.3, 0.6, 0)).squaredNorm()) / 0.02);
    e.values.row(f) << 0.4 * g, 0.1 * c.x(), 0, 1 + 0.3 * g, 1, 1 - 0.2 * g, 0.1 * g, 0, 0;
  }
  double last_rot = 1e9, last_skew = 1e9;
  for (int budget : {10, 40, 160}) {
    const AnchorSelection s = select_anchors(L, adj, {e}, budget);
    CHECK(static_cast<int>(s.faces.size()) == budget);
    CHECK(std::set<int>(s.faces.begin(), s.faces.end()).size() == s.faces.size());
    CHECK(s.final_rotation_error <= last_rot);
    CHECK(s.final_skew_error <= last_skew);
    last_rot = s.final_rotation_error;
    last_skew = s.final_skew_error;
  }
  CHECK(last_rot < 0.05 * 0.4);
  const AnchorSelection all = select_anchors(L, adj, {e}, static_cast<int>(m.F.rows()));
  CHECK(all.faces.size() == static_cast<size_t>(m.F.rows()));
}

TEST_CASE("greedy anchors with a tolerance: stop before the budget at an error within it; unreachable = the budget") {
  const TriMesh m = test::jittered_grid(20, 16, 0.3);
  const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(m.F);
  const Eigen::MatrixXi adj = dual_adjacency(m.F);
  EncodedExample e;
  e.values.resize(m.F.rows(), 9);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3;
    const double g = std::exp(-((c - Eigen::RowVector3d(0.3, 0.6, 0)).squaredNorm()) / 0.02);
    e.values.row(f) << 0.4 * g, 0.1 * c.x(), 0, 1 + 0.3 * g, 1, 1 - 0.2 * g, 0.1 * g, 0, 0;
  }
  const int n = static_cast<int>(m.F.rows());
  // The oracle: the same measure recomputed from the chosen faces through harmonic_interpolation.
  auto error_of = [&](const std::vector<int>& faces) {
    Eigen::MatrixXd values(faces.size(), 9);
    for (size_t i = 0; i < faces.size(); ++i) values.row(static_cast<Eigen::Index>(i)) = e.values.row(faces[i]);
    return relative_field_error({e}, {harmonic_interpolation(L, faces, values)});
  };
  const double tolerance = 0.05;
  for (int budget : {n, 400}) {  // tolerance alone (every face allowed), and with a budget it does not reach
    const AnchorSelection s = select_anchors(L, adj, {e}, budget, tolerance);
    INFO("budget " << budget << ": " << s.faces.size() << " anchors, field error " << s.field_error);
    CHECK(s.tolerance_met);
    CHECK(static_cast<int>(s.faces.size()) < budget / 2);
    CHECK(s.field_error <= tolerance);
    CHECK(s.field_error == Approx(error_of(s.faces)).epsilon(1e-9));
  }
  // Budget first: 12 anchors cannot reach 1e-4; the selection stops at the budget and says so.
  const AnchorSelection b = select_anchors(L, adj, {e}, 12, 1e-4);
  CHECK(b.faces.size() == 12);
  CHECK_FALSE(b.tolerance_met);
  CHECK(b.field_error > 1e-4);
  CHECK(b.field_error == Approx(error_of(b.faces)).epsilon(1e-9));
  // Without a tolerance the budget alone decides, and the error is reported all the same.
  const AnchorSelection c = select_anchors(L, adj, {e}, 12);
  CHECK(c.faces == b.faces);
  CHECK(c.field_error == Approx(b.field_error));
  // relative_field_error: 0 for the truth itself, 1 for the rest pose (identity everywhere).
  CHECK(relative_field_error({e}, {e.values}) == 0);
  const Eigen::MatrixXd rest = identity_encoding().replicate(n, 1);
  CHECK(relative_field_error({e}, {rest}) == Approx(1.0));
}

TEST_CASE("decode_transform: Rodrigues' formula agrees with Eigen's angle-axis rotation times S") {
  Eigen::Matrix3d S;
  S << 1.1, 0.05, -0.02, 0.05, 0.9, 0.03, -0.02, 0.03, 1.2;
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e-9, -2e-9, 0), Eigen::Vector3d(0.3, -0.2, 0.1),
                                  // either side of the switch from the series to the closed form (|r| = 0.5)
                                  Eigen::Vector3d(0.3, 0.3999, 0), Eigen::Vector3d(-0.3, 0, 0.4001),
                                  Eigen::Vector3d(2.0, 1.5, -1.0), Eigen::Vector3d(0, 0, M_PI)}) {
    const double v[9] = {r.x(), r.y(), r.z(), S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2)};
    const double t = r.norm();
    const Eigen::Matrix3d Q = t > 0 ? Eigen::AngleAxisd(t, r / t).toRotationMatrix() : Eigen::Matrix3d::Identity();
    CHECK((decode_transform(v) - Q * S).norm() < 1e-14);
  }
}
