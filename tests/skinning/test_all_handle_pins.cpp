// `pin: all-handles` (thesis 2.7): every handle vertex a Dirichlet vertex moved by its own bone.
// Oracles: the pins' rigid images computed here from the pose; a second solver (Eigen's SparseLU on
// the full Laplacian, partitioned here) for the free vertices; the rigid motion of a mesh that is all
// handle; and a two-part mesh that the root-handle rule cannot pin.
#include <catch2/catch.hpp>
#include <Eigen/SparseLU>
#include <cmath>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/handles.hpp"
#include "skinning/poisson_pins.hpp"
#include "skinning/skeletal_deformer.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()));
}
SkinningOptions all_handles() {
  SkinningOptions o;
  o.all_handles = true;
  return o;
}
/// Max over handle vertices of |x_v - T_bone(v) rest_v|, over the largest such image norm.
double handle_gap(const Eigen::MatrixXd& X, const Eigen::MatrixXd& rest, const Eigen::VectorXi& handles,
                  const BoneTransforms& T) {
  double gap = 0, scale = 0;
  for (int v = 0; v < handles.size(); ++v) {
    if (handles(v) < 0) continue;
    const Eigen::Vector3d image = T[handles(v)] * Eigen::Vector3d(rest.row(v));
    gap = std::max(gap, (Eigen::Vector3d(X.row(v)) - image).norm());
    scale = std::max(scale, image.norm());
  }
  return gap / scale;
}
}  // namespace

TEST_CASE("all-handle pins: every handle vertex, ascending, with its own bone") {
  const test::TubeSkeleton t = test::tube_skeleton(8, 10);
  const StitchPins p = all_handle_pins(t.handles);
  std::vector<int> expect;
  for (int v = 0; v < t.handles.size(); ++v)
    if (t.handles(v) >= 0) expect.push_back(v);
  CHECK(p.vertices == expect);
  REQUIRE(p.bones.size() == expect.size());
  for (size_t k = 0; k < expect.size(); ++k) CHECK(p.bones[k] == t.handles(expect[k]));
  CHECK(p.part_pinned == 0);
}

TEST_CASE("all-handles: handle vertices land on their bones' rigid images; the rest solves eq. 2.3 with them") {
  const test::TubeSkeleton t = test::tube_skeleton(16, 30);
  const SkeletalDeformer rig(t.mesh, t.skel, t.handles, all_handles());
  REQUIRE(rig.stitcher().mode() == PinMode::kRootHandle);  // Dirichlet pins
  const std::vector<Eigen::Quaterniond> pose = {about({0.2, 1, 0}, 25), about({1, 0, 0.3}, 70), about({0, 1, 1}, -50)};
  const BoneTransforms T = forward_kinematics(t.skel, pose, Eigen::Vector3d(0.3, -0.1, 0.4));
  const Eigen::MatrixXd X = rig.pose(T);
  // (1) the property that fails if a pin followed the wrong bone or were not Dirichlet.
  CHECK(handle_gap(X, t.mesh.V, t.handles, T) < 1e-12);
  // With translation pins the middle and end handles are not on their bones' images (the gap of
  // Fig. 2.7): the check above is not met by construction of any stitch.
  SkinningOptions translation;
  translation.root_bone = 0;
  const SkeletalDeformer loose(t.mesh, t.skel, t.handles, translation);
  CHECK(handle_gap(loose.pose(T), t.mesh.V, t.handles, T) > 1e-4);

  // (2) a second solver: L x = div S with x fixed at the pins, partitioned and solved by SparseLU.
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(t.mesh);
  const Eigen::MatrixXd b = rig.stitcher().divergence(rig.face_transforms(T));
  const int nv = static_cast<int>(t.mesh.V.rows());
  std::vector<int> index(nv, -1);
  int nfree = 0;
  for (int v = 0; v < nv; ++v)
    if (t.handles(v) < 0) index[v] = nfree++;
  Eigen::MatrixXd fixed_x = Eigen::MatrixXd::Zero(nv, 3);
  for (int v = 0; v < nv; ++v)
    if (t.handles(v) >= 0) fixed_x.row(v) = (T[t.handles(v)] * Eigen::Vector3d(t.mesh.V.row(v))).transpose();
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd rhs(nfree, 3);
  for (int v = 0; v < nv; ++v)
    if (index[v] >= 0) rhs.row(index[v]) = b.row(v);
  for (int k = 0; k < L.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it) {
      const int r = static_cast<int>(it.row()), c = static_cast<int>(it.col());
      if (index[r] < 0) continue;
      if (index[c] >= 0)
        trip.emplace_back(index[r], index[c], it.value());
      else
        rhs.row(index[r]) -= it.value() * fixed_x.row(c);
    }
  Eigen::SparseMatrix<double> Lff(nfree, nfree);
  Lff.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Lff);
  REQUIRE(lu.info() == Eigen::Success);
  const Eigen::MatrixXd xf = lu.solve(rhs);
  double worst = 0;
  for (int v = 0; v < nv; ++v)
    if (index[v] >= 0) worst = std::max(worst, (X.row(v) - xf.row(index[v])).norm());
  CHECK(worst < 1e-9 * X.norm() / std::sqrt(double(nv)));
}

TEST_CASE("all-handles: a mesh that is all handle of one bone moves exactly rigidly") {
  test::TubeSkeleton t = test::tube_skeleton(12, 8);
  Eigen::MatrixXd J(2, 3);
  J << 0, 0, 0, 0, 0, 3;
  Eigen::MatrixXi B(1, 2);
  B << 0, 1;
  const Skeleton one = make_skeleton(J, B);
  const Eigen::VectorXi handles = Eigen::VectorXi::Zero(t.mesh.V.rows());
  const SkeletalDeformer rig(t.mesh, one, handles, all_handles());
  CHECK(rig.stitcher().pins().size() == static_cast<size_t>(t.mesh.V.rows()));
  const Eigen::Quaterniond q = about({0.3, -0.5, 0.8}, 117);
  const Eigen::Vector3d shift(0.4, -2, 1.5);
  const BoneTransforms T = forward_kinematics(one, {q}, shift);
  const Eigen::MatrixXd expect = (t.mesh.V * q.toRotationMatrix().transpose()).rowwise() + shift.transpose();
  CHECK((rig.pose(T) - expect).norm() <= 1e-12 * expect.norm());
}

TEST_CASE("all-handles pins a part with no root-handle vertex by its own handles; root-handle cannot") {
  // Two tubes side by side: the first holds bones 0 and 2's handles, the second only bone 2's.
  const test::TubeSkeleton t = test::tube_skeleton(10, 12, false);
  const long n = t.mesh.V.rows(), nf = t.mesh.F.rows();
  TriMesh two;
  two.V.resize(2 * n, 3);
  two.V << t.mesh.V, t.mesh.V.rowwise() + Eigen::RowVector3d(2, 0, 0);
  two.F.resize(2 * nf, 3);
  two.F << t.mesh.F, t.mesh.F.array() + static_cast<int>(n);
  Eigen::VectorXi handles(2 * n);
  handles << t.handles, t.handles;
  for (long v = n; v < 2 * n; ++v)
    if (handles(v) == 0) handles(v) = -1;
  SkinningOptions root;
  root.pin = PinMode::kRootHandle;
  root.root_bone = 0;
  CHECK_THROWS_AS(SkeletalDeformer(two, t.skel, handles, root), InputError);
  const SkeletalDeformer rig(two, t.skel, handles, all_handles());
  const BoneTransforms T =
      forward_kinematics(t.skel, {about({1, 0, 0}, 20), about({0, 1, 0}, 60), about({1, 1, 0}, 30)});
  CHECK(handle_gap(rig.pose(T), two.V, handles, T) < 1e-12);
}
