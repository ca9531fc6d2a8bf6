// Displacement pose-space deformation ([LCF00], the psd baseline). Oracles: the interpolation
// property (at an example's own pose PSD returns the example), LBS itself (no displacement), and the
// LBS collapse of a half-and-half vertex under a half turn (a singular blend, refused).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/pose_space_displacement.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/wpsd.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
struct PsdRig {
  test::TubeSkeleton t = test::tube_skeleton(16, 30);
  InfluenceFields fields;
  SparseWeights weights;
};
PsdRig psd_rig() {
  PsdRig r;
  r.fields = influence_fields(r.t.mesh, cotangent_laplacian(r.t.mesh), r.t.handles, 3);
  r.weights = truncate_weights(r.fields.W, 1.0);
  return r;
}
/// #B by 3 rotation vectors (radians).
Eigen::MatrixXd rotvecs(std::initializer_list<Eigen::Vector3d> r) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r.size()), 3);
  int i = 0;
  for (const Eigen::Vector3d& v : r) m.row(i++) = v.transpose();
  return m;
}
/// A shape no LBS gives: the rest mesh bulged radially by a bump along z, then posed by LBS.
Eigen::MatrixXd example_shape(const PsdRig& r, const BoneTransforms& T, double amount, double centre) {
  Eigen::MatrixXd V = r.t.mesh.V;
  for (int v = 0; v < V.rows(); ++v) {
    const double z = V(v, 2), s = 1 + amount * std::exp(-std::pow((z - centre) / 0.3, 2));
    V(v, 0) *= s;
    V(v, 1) *= s;
  }
  return linear_blend_skinning(V, r.weights, T);
}
}  // namespace

TEST_CASE("psd reproduces each example at its own pose (the interpolation property of PSD)") {
  const PsdRig r = psd_rig();
  const Eigen::MatrixXd p1 = rotvecs({{0, 0, 0}, {0.9, 0, 0}, {0, 0, 0}});
  const Eigen::MatrixXd p2 = rotvecs({{0, 0, 0}, {0, 0, 0}, {0, -0.7, 0.2}});
  std::vector<Eigen::MatrixXd> x, d;
  Eigen::MatrixXd poses(2, 9);
  int k = 0;
  for (const Eigen::MatrixXd* p : {&p1, &p2}) {
    const BoneTransforms T = forward_kinematics(r.t.skel, quaternions_from_rotation_vectors(*p));
    x.push_back(example_shape(r, T, 0.2 + 0.1 * k, 1.0 + 0.5 * k));
    d.push_back(rest_frame_displacement(r.t.mesh.V, r.weights, T, x.back(), "eg.obj"));
    poses.row(k++) = pose_row(*p);
  }
  const WpsdModel m = vertex_wpsd_model(r.fields.W, r.t.skel.bone_parent, poses);
  REQUIRE(m.rows() == r.t.mesh.V.rows());
  const double diag = (r.t.mesh.V.colwise().maxCoeff() - r.t.mesh.V.colwise().minCoeff()).norm();
  k = 0;
  for (const Eigen::MatrixXd* p : {&p1, &p2}) {
    const BoneTransforms T = forward_kinematics(r.t.skel, quaternions_from_rotation_vectors(*p));
    const Eigen::MatrixXd X = pose_space_displacement(r.t.mesh.V, blend_displacements(wpsd_weights(m, *p), d), r.weights, T);
    CHECK((X - x[k]).cwiseAbs().maxCoeff() < 1e-9 * diag);
    // Not met by LBS alone: the examples carry a bulge.
    CHECK((linear_blend_skinning(r.t.mesh.V, r.weights, T) - x[k]).cwiseAbs().maxCoeff() > 1e-2 * diag);
    ++k;
  }
  // Halfway between the rest pose and example 1, half of its displacement (the linear term of WPSD).
  const Eigen::MatrixXd half = 0.5 * p1;
  const Eigen::MatrixXd a = wpsd_weights(m, half);
  CHECK((blend_displacements(a, d) - 0.5 * d[0]).cwiseAbs().maxCoeff() < 1e-6 * diag);
}

TEST_CASE("psd without displacement is LBS exactly, with no examples or zero ones") {
  const PsdRig r = psd_rig();
  const BoneTransforms T =
      forward_kinematics(r.t.skel, quaternions_from_rotation_vectors(rotvecs({{0.1, 0.2, 0}, {0.8, 0, 0.1}, {0, -0.6, 0}})),
                         Eigen::Vector3d(0.2, 0.1, -0.3));
  const Eigen::MatrixXd lbs = linear_blend_skinning(r.t.mesh.V, r.weights, T);
  const long nv = r.t.mesh.V.rows();
  // No examples: only the rest pose's weight.
  const Eigen::MatrixXd none = blend_displacements(Eigen::MatrixXd::Ones(nv, 1), {});
  CHECK(pose_space_displacement(r.t.mesh.V, none, r.weights, T) == lbs);
  // An example that is LBS at its own pose has zero rest-frame displacement (up to rounding).
  const Eigen::MatrixXd d = rest_frame_displacement(r.t.mesh.V, r.weights, T, lbs, "eg.obj");
  CHECK(d.cwiseAbs().maxCoeff() < 1e-12);
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(nv, 3);
  CHECK(pose_space_displacement(r.t.mesh.V, blend_displacements(Eigen::MatrixXd::Constant(nv, 2, 0.5), {zero}), r.weights, T) == lbs);
}

TEST_CASE("psd refuses an example with the wrong vertex count and a pose where LBS collapses a vertex") {
  const PsdRig r = psd_rig();
  const BoneTransforms rest(3, Eigen::Affine3d::Identity());
  const Eigen::MatrixXd short_mesh = r.t.mesh.V.topRows(10);
  CHECK_THROWS_AS(rest_frame_displacement(r.t.mesh.V, r.weights, rest, short_mesh, "eg.obj", " (job.json: /examples/0/mesh)"),
                  InputError);
  CHECK_THROWS_WITH(rest_frame_displacement(r.t.mesh.V, r.weights, rest, short_mesh, "eg.obj", " (job.json: /examples/0/mesh)"),
                    Catch::Contains("eg.obj") && Catch::Contains("10 vertices") && Catch::Contains("/examples/0/mesh"));
  // One vertex weighted half and half between bones 0 and 1, bone 1 turned by 180 degrees about z:
  // M = (I + Rz(pi)) / 2 = diag(0, 0, 1), singular.
  SparseWeights w;
  w.offset = {0, 2};
  w.bone = {0, 1};
  w.weight = {0.5, 0.5};
  BoneTransforms T(2, Eigen::Affine3d::Identity());
  T[1] = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
  const Eigen::MatrixXd v = (Eigen::MatrixXd(1, 3) << 1, 2, 3).finished();
  CHECK_THROWS_WITH(rest_frame_displacement(v, w, T, v, "eg.obj"), Catch::Contains("singular at vertex 0"));
}
