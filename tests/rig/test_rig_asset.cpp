// read_rig on Debian's skinned test assets: counts, weights, bind pose, skeleton.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "rig/rig_asset.hpp"
#include "rig/rig_pose.hpp"
#include "rig_assets.hpp"

using namespace deform;

namespace {

void check_weights(const RigAsset& a) {
  REQUIRE(a.weights.rows() == a.rest.V.rows());
  REQUIRE(a.weights.cols() == a.bone_count());
  const Eigen::VectorXd sums = a.weights * Eigen::VectorXd::Ones(a.bone_count());
  CHECK((sums.array() - 1).abs().maxCoeff() < 1e-12);
  for (int k = 0; k < a.weights.outerSize(); ++k)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(a.weights, k); it; ++it) REQUIRE(it.value() > 0);
}

double max_identity_error(const std::vector<Eigen::Affine3d>& T, double scale) {
  double e = 0;
  for (const auto& t : T) {
    e = std::max(e, (t.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
    e = std::max(e, t.translation().norm() / scale);
  }
  return e;
}

double diag(const RigAsset& a) { return (a.rest.V.colwise().maxCoeff() - a.rest.V.colwise().minCoeff()).norm(); }

}  // namespace

TEST_CASE("rig: animation_with_skeleton.fbx has its 14 skinned bones, a welded mesh and one animation") {
  RIG_MODEL_OR_SKIP(path, "FBX/animation_with_skeleton.fbx");
  const RigAsset a = read_rig(path);
  CHECK(a.bone_count() == 14);
  CHECK(a.bone_names.front() == "Bone");
  // assimp gives 4224 corners; welded by position they are the 2,464 vertices `assimp info` reports
  // (its JoinIdenticalVertices step), less those that differ only by normal or uv.
  CHECK(a.rest.V.rows() < 4224);
  CHECK(a.rest.F.rows() == 2112 - a.dropped_faces);
  CHECK(a.part_names == std::vector<std::string>{"Cube.001"});
  CHECK(a.uv.rows() == a.rest.V.rows());
  CHECK(a.corner_uv.rows() == 3 * a.rest.F.rows());
  check_weights(a);
  CHECK(a.unweighted_bones.empty());
  REQUIRE(a.animations.size() == 1);
  CHECK(a.animations[0].frame_rate == 24);
  // Bone parents follow the node tree: Bone.001's parent is Bone, Bone.007's (a child of Armature) none.
  CHECK(a.skeleton.bone_parent(1) == 0);
  CHECK(a.skeleton.bone_parent(7) == -1);
  // The file's nodes are at the bind pose except Bone.005 and Bone.006, which its artist turned after
  // binding: the static pose is the identity on the 12 others.
  auto T = rig_static_pose(a);
  CHECK(max_identity_error(T, diag(a)) > 0.1);
  T.erase(T.begin() + 5, T.begin() + 7);
  CHECK(max_identity_error(T, diag(a)) < 1e-5);
}

TEST_CASE("rig: huesitos.fbx reports its bone without weights") {
  RIG_MODEL_OR_SKIP(path, "FBX/huesitos.fbx");
  const RigAsset a = read_rig(path);
  CHECK(a.bone_count() == 9);
  CHECK(a.rest.V.rows() > 0);
  check_weights(a);
  REQUIRE(a.unweighted_bones.size() == 1);
  CHECK(a.bone_names[static_cast<size_t>(a.unweighted_bones[0])] == "Bone.005");
  CHECK(a.animations.at(0).frame_rate == 25);
  CHECK(max_identity_error(rig_static_pose(a), diag(a)) < 1e-5);
}

TEST_CASE("rig: BCN_Epileptic.X merges its 3 meshes with 54 bones in scene order") {
  RIG_MODEL_OR_SKIP(path, "X/BCN_Epileptic.X");
  const RigAsset a = read_rig(path);
  CHECK(a.bone_count() == 54);
  REQUIRE(a.part_names == std::vector<std::string>{"Torso", "Head", "Legs"});
  // 5898 + 6108 + 3372 corners (a triangle soup in assimp) welded into connected parts, each part's
  // vertices contiguous and in mesh order.
  CHECK(a.rest.V.rows() < 5898 + 6108 + 3372);
  for (Eigen::Index v = 1; v < a.part.size(); ++v) REQUIRE(a.part(v) >= a.part(v - 1));
  CHECK(a.source_vertex.size() == 3);
  CHECK(a.source_vertex[1].size() == 6108);
  CHECK(a.source_vertex[1].minCoeff() == (a.part.array() == 0).count());
  CHECK(a.dropped_faces == 0);
  check_weights(a);
  CHECK(a.unweighted_bones.empty());
  CHECK(a.animations.at(0).name == "Epileptisch");
  CHECK(a.animations[0].frame_rate == 0);  // .x tick rates (4800) are not frame rates
}

TEST_CASE("rig: one mesh chosen by name, and the errors that list what exists") {
  RIG_MODEL_OR_SKIP(path, "X/BCN_Epileptic.X");
  const RigAsset head = read_rig(path, RigImportOptions{"Head"});
  CHECK(head.part_names == std::vector<std::string>{"Head"});
  CHECK(head.bone_count() == 20);
  try {
    read_rig(path, RigImportOptions{"Tail"});
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find(path) != std::string::npos);
    CHECK(m.find("no mesh named 'Tail'") != std::string::npos);
    CHECK(m.find("'Torso'") != std::string::npos);
    CHECK(m.find("'Legs'") != std::string::npos);
  }
}

TEST_CASE("rig: anim_test.x keeps its two skin bones that have no node, at their bind") {
  RIG_MODEL_OR_SKIP(path, "X/anim_test.x");
  const RigAsset a = read_rig(path);
  CHECK(a.bone_count() == 4);
  CHECK(a.bone_node[2] == -1);
  CHECK(a.bone_node[3] == -1);
  check_weights(a);
  bool warned = false;
  for (const auto& w : a.warnings) warned = warned || w.find("'joint3' has no node") != std::string::npos;
  CHECK(warned);
  const auto T = rig_pose_at(a, a.animations.at(0), 0.5);
  CHECK(T[2].matrix().isIdentity(0));
}

TEST_CASE("rig: simple_skin.gltf has 2 joints and 10 vertices") {
  RIG_MODEL_OR_SKIP(path, "glTF2/simple_skin/simple_skin.gltf");
  const RigAsset a = read_rig(path);
  CHECK(a.bone_count() == 2);
  CHECK(a.rest.V.rows() == 10);
  CHECK(a.rest.F.rows() == 8);
  CHECK(a.uv.rows() == 0);
  check_weights(a);
  CHECK(a.skeleton.bone_parent(1) == 0);
  // Its nodes are not at its bind: the inverse bind matrices put the joints at x = 0.5, the nodes at
  // x = 0, so the static pose moves the whole skin rigidly, the same on both bones.
  const auto T = rig_static_pose(a);
  CHECK(T[0].matrix().isApprox(T[1].matrix(), 1e-12));
  CHECK(T[0].linear().isIdentity(1e-12));
  // The leaf bone's tip: half the parent bone along its direction, away from its source.
  CHECK((a.skeleton.joints.row(3) - a.skeleton.joints.row(1)).norm() > 0);
}

TEST_CASE("rig: a file assimp cannot read is refused with its message, naming the file") {
  const std::string bad = std::string(DEFORM_DATA) + "/../README.md";
  try {
    read_rig(bad);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("README.md") != std::string::npos);
    CHECK(std::string(e.what()).find("assimp cannot read it") != std::string::npos);
  }
  CHECK_THROWS_AS(read_rig("/nonexistent/character.fbx"), InputError);
}
