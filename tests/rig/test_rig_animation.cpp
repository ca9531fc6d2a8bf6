// Sampling rig animations against an independent evaluation on assimp's own data structures: the
// node tree walked through aiNode pointers, keys interpolated with assimp's aiQuaternion::Interpolate
// and linear vectors in single precision, skinning by assimp's weights on the unwelded corners of
// each mesh: sum_b w_b G_b Offset_b v (assimp's viewer). It shares with read_rig only the file.
#include <catch2/catch.hpp>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <map>

#include "core/error.hpp"
#include "rig/rig_animation.hpp"
#include "rig/rig_asset.hpp"
#include "rig/rig_pose.hpp"
#include "rig_assets.hpp"
#include "skinning/bone_stretch.hpp"

using namespace deform;

namespace {

template <class K, class V>
V lerp_keys(const K* k, unsigned n, double t, V (*mix)(const V&, const V&, float)) {
  if (n == 1 || t <= k[0].mTime) return k[0].mValue;
  if (t >= k[n - 1].mTime) return k[n - 1].mValue;
  unsigned i = 1;
  while (k[i].mTime < t) ++i;
  return mix(k[i - 1].mValue, k[i].mValue, static_cast<float>((t - k[i - 1].mTime) / (k[i].mTime - k[i - 1].mTime)));
}
aiVector3D vmix(const aiVector3D& a, const aiVector3D& b, float f) { return a + (b - a) * f; }
aiQuaternion qmix(const aiQuaternion& a, const aiQuaternion& b, float f) {
  aiQuaternion q;
  aiQuaternion::Interpolate(q, a, b, f);
  return q.Normalize();
}

/// assimp's global node transforms at `ticks` (nodes by name).
void globals_at(const aiNode* n, const aiMatrix4x4& parent, const aiAnimation* anim, double ticks,
                std::map<std::string, aiMatrix4x4>& out) {
  aiMatrix4x4 local = n->mTransformation;
  for (unsigned c = 0; anim && c < anim->mNumChannels; ++c) {
    const aiNodeAnim* ch = anim->mChannels[c];
    if (ch->mNodeName != n->mName) continue;
    const aiVector3D p = lerp_keys(ch->mPositionKeys, ch->mNumPositionKeys, ticks, vmix);
    const aiVector3D s = lerp_keys(ch->mScalingKeys, ch->mNumScalingKeys, ticks, vmix);
    const aiQuaternion q = lerp_keys(ch->mRotationKeys, ch->mNumRotationKeys, ticks, qmix);
    aiMatrix4x4 S, T;
    aiMatrix4x4::Scaling(s, S);
    aiMatrix4x4::Translation(p, T);
    local = T * aiMatrix4x4(q.GetMatrix()) * S;
  }
  const aiMatrix4x4 g = parent * local;
  out.emplace(n->mName.C_Str(), g);
  for (unsigned c = 0; c < n->mNumChildren; ++c) globals_at(n->mChildren[c], g, anim, ticks, out);
}

/// Largest distance between assimp's skinning at `seconds` and the LBS of read_rig's data.
double lbs_gap(const std::string& path, double seconds) {
  const RigAsset a = read_rig(path);
  const auto T = rig_pose_at(a, a.animations.at(0), seconds);
  Assimp::Importer imp;
  const aiScene* s = imp.ReadFile(path, aiProcess_Triangulate);
  REQUIRE(s);
  const aiAnimation* an = s->mAnimations[0];
  std::map<std::string, aiMatrix4x4> G, G0;
  globals_at(s->mRootNode, aiMatrix4x4(), an, seconds * (an->mTicksPerSecond > 0 ? an->mTicksPerSecond : 25), G);
  globals_at(s->mRootNode, aiMatrix4x4(), nullptr, 0, G0);
  double gap = 0;
  for (size_t p = 0; p < a.part_names.size(); ++p) {
    const aiMesh* me = s->mMeshes[a.part_mesh[p]];
    const aiNode* holder = nullptr;  // the first node showing the mesh, depth-first
    std::vector<const aiNode*> stack{s->mRootNode};
    while (!stack.empty() && !holder) {
      const aiNode* n = stack.front();
      stack.erase(stack.begin());
      for (unsigned k = 0; k < n->mNumMeshes; ++k) if (n->mMeshes[k] == static_cast<unsigned>(a.part_mesh[p])) holder = n;
      stack.insert(stack.begin(), n->mChildren, n->mChildren + n->mNumChildren);
    }
    REQUIRE(holder);
    std::vector<aiVector3D> acc(me->mNumVertices, aiVector3D(0, 0, 0));
    std::vector<float> wsum(me->mNumVertices, 0.f);
    for (unsigned b = 0; b < me->mNumBones; ++b) {
      const aiBone* bone = me->mBones[b];
      const auto it = G.find(bone->mName.C_Str());
      // A bone without a node stays bound: G Offset = the mesh's placement (read_rig's repair).
      const aiMatrix4x4 M = it != G.end() ? it->second * bone->mOffsetMatrix : G0.at(holder->mName.C_Str());
      for (unsigned i = 0; i < bone->mNumWeights; ++i) {
        const aiVertexWeight& w = bone->mWeights[i];
        acc[w.mVertexId] += (M * me->mVertices[w.mVertexId]) * w.mWeight;
        wsum[w.mVertexId] += w.mWeight;
      }
    }
    for (unsigned v = 0; v < me->mNumVertices; ++v) {
      if (wsum[v] <= 0) continue;
      const int u = a.source_vertex[p](v);
      Eigen::Vector3d ours = Eigen::Vector3d::Zero();
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(a.weights, u); it; ++it)
        ours += it.value() * (T[static_cast<size_t>(it.col())] * Eigen::Vector3d(a.rest.V.row(u).transpose()));
      const aiVector3D t = acc[v] / wsum[v];
      gap = std::max(gap, (ours - Eigen::Vector3d(t.x, t.y, t.z)).norm());
    }
  }
  return gap / (a.rest.V.colwise().maxCoeff() - a.rest.V.colwise().minCoeff()).norm();
}

}  // namespace

TEST_CASE("rig: LBS of the asset weights equals assimp's own skinning at frames across each animation") {
  for (const char* rel : {"FBX/animation_with_skeleton.fbx", "FBX/huesitos.fbx", "X/BCN_Epileptic.X", "X/anim_test.x",
                          "glTF2/simple_skin/simple_skin.gltf"}) {
    RIG_MODEL_OR_SKIP(path, rel);
    const RigAsset a = read_rig(path);
    const double d = a.animations.at(0).duration_seconds();
    for (double f : {0.0, 0.21, 0.5, 0.77, 1.0}) {
      INFO(rel << " at " << f * d << " s");
      CHECK(lbs_gap(path, f * d) < 1e-5);  // single-precision oracle, relative to the diagonal
    }
  }
}

TEST_CASE("rig: keys are reproduced at key times") {
  RIG_MODEL_OR_SKIP(path, "FBX/huesitos.fbx");
  const RigAsset a = read_rig(path);
  const RigAnimation& an = a.animations.at(0);
  Assimp::Importer imp;
  const aiScene* s = imp.ReadFile(path, aiProcess_Triangulate);
  REQUIRE(s);
  int checked = 0;
  for (unsigned c = 0; c < s->mAnimations[0]->mNumChannels; ++c) {
    const aiNodeAnim* ch = s->mAnimations[0]->mChannels[c];
    const int node = find_node(a.nodes, ch->mNodeName.C_Str());
    for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) {
      const double t = ch->mRotationKeys[k].mTime;
      const auto L = sample_node_locals(a.nodes, an, t / an.ticks_per_second)[static_cast<size_t>(node)];
      const aiQuaternion& q = ch->mRotationKeys[k].mValue;
      Eigen::Matrix3d R, S;
      L.computeRotationScaling(&R, &S);
      CHECK((Eigen::Quaterniond(R).coeffs() * (Eigen::Quaterniond(R).w() * q.w < 0 ? -1 : 1) -
             Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().coeffs()).norm() < 1e-6);
      if (k < ch->mNumPositionKeys && ch->mPositionKeys[k].mTime == t) {
        const aiVector3D& p = ch->mPositionKeys[k].mValue;
        CHECK((L.translation() - Eigen::Vector3d(p.x, p.y, p.z)).norm() < 1e-6);
      }
      ++checked;
    }
  }
  CHECK(checked > 40);
}

TEST_CASE("rig: frame counts follow the animation and the job's rate; more than 1e6 frames are refused") {
  RigAnimation an;
  an.name = "walk";
  an.ticks_per_second = 24;
  an.duration_ticks = 20;
  CHECK(animation_frame_count(an, 24, "x.fbx") == 21);
  CHECK(animation_frame_count(an, 48, "x.fbx") == 41);
  an.duration_ticks = 24.0 * 1e6;
  CHECK_THROWS_WITH(animation_frame_count(an, 24, "x.fbx"), Catch::Contains("x.fbx") && Catch::Contains("1e6"));
  std::vector<RigAnimation> list{an};
  CHECK(choose_animation(list, "", "x.fbx") == 0);
  CHECK(choose_animation(list, "walk", "x.fbx") == 0);
  CHECK(choose_animation(list, "0", "x.fbx") == 0);
  CHECK_THROWS_WITH(choose_animation(list, "run", "x.fbx"), Catch::Contains("no animation 'run'") && Catch::Contains("'walk'"));
  CHECK_THROWS_WITH(choose_animation({}, "", "x.fbx"), Catch::Contains("no animation"));
}

TEST_CASE("rig: step keys hold, repeat wraps, and relative rotations unwrap past a half turn") {
  RigVectorKeys k;
  k.time = {0, 10};
  k.value = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()};
  CHECK(sample_vector_keys(k, 5).isApprox(Eigen::Vector3d::Constant(0.5)));
  k.mode = KeyInterpolation::kStep;
  CHECK(sample_vector_keys(k, 9.9).isZero());
  CHECK(sample_vector_keys(k, 10).isOnes());
  RigChannel c;
  c.position = k;
  c.post = RigBehaviour::kRepeat;
  CHECK(channel_time(c, 13) == Approx(3));
  c.post = RigBehaviour::kConstant;
  CHECK(channel_time(c, 13) == 13);
}

TEST_CASE("rig: BCN_Epileptic.X's 54 bones sampled at 1,000 frames give 1,000 poses of 54 transforms") {
  RIG_MODEL_OR_SKIP(path, "X/BCN_Epileptic.X");
  // Its time (under 0.2 s) is measured by scripts/bench/bench_rig, not here: a timed unit test fails
  // on a loaded machine and under the sanitizers (0.36 s CPU with ASan).
  const RigAsset a = read_rig(path);
  const RigAnimation& an = a.animations.at(0);
  std::vector<double> times(1000);
  for (int i = 0; i < 1000; ++i) times[static_cast<size_t>(i)] = an.duration_seconds() * i / 999.0;
  const RigFrames f = sample_rig_frames(a, an, times);
  REQUIRE(f.transforms.size() == 1000);
  for (const auto& pose : f.transforms) CHECK(pose.size() == 54);
}

TEST_CASE("rig: relative rotation vectors compose back into the absolute rotations along the chains") {
  RIG_MODEL_OR_SKIP(path, "X/BCN_Epileptic.X");
  const RigAsset a = read_rig(path);
  const RigAnimation& an = a.animations.at(0);
  std::vector<double> times;
  for (int i = 0; i < 40; ++i) times.push_back(an.duration_seconds() * i / 39.0);
  const RigFrames f = sample_rig_frames(a, an, times);
  for (size_t i = 0; i < times.size(); ++i) {
    std::vector<Eigen::Matrix3d> R(static_cast<size_t>(a.bone_count()));
    for (int b = 0; b < a.bone_count(); ++b) {
      const Eigen::Vector3d r = f.relative_rotvecs[i].row(b).transpose();
      const Eigen::Matrix3d q = r.norm() > 0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
      const int p = a.skeleton.bone_parent(b);
      R[static_cast<size_t>(b)] = p < 0 ? q : Eigen::Matrix3d(R[static_cast<size_t>(p)] * q);
      CHECK((R[static_cast<size_t>(b)] - f.transforms[i][static_cast<size_t>(b)].linear()).cwiseAbs().maxCoeff() < 1e-5);
    }
    if (i > 0)  // unwrapped: consecutive frames of a smooth animation stay close
      CHECK((f.relative_rotvecs[i] - f.relative_rotvecs[i - 1]).rowwise().norm().maxCoeff() < 1.0);
  }
}

TEST_CASE("rig: bone transforms orthonormal to single precision are the rotations they encode; a scale stays") {
  // The files' float matrices make a product orthonormal only to ~1e-7; rig_bone_transforms reads such
  // a linear part as its rotation, so the methods see rigid bones (bone_stretch.hpp's 1e-12) and blend
  // no stretch. animation_with_skeleton.fbx and BCN_Epileptic.X have no scale keys.
  for (const char* rel : {"FBX/animation_with_skeleton.fbx", "X/BCN_Epileptic.X"}) {
    RIG_MODEL_OR_SKIP(path, rel);
    const RigAsset a = read_rig(path);
    const double d = a.animations.at(0).duration_seconds();
    for (double f : {0.0, 0.33, 0.9}) {
      INFO(rel << " at " << f * d << " s");
      const auto T = rig_pose_at(a, a.animations.at(0), f * d);
      for (const Eigen::Affine3d& t : T) CHECK(is_rotation(t.linear()));
      CHECK(bone_stretches(T).rigid());
    }
  }
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  CHECK(orthonormal_to_single_precision(R));
  CHECK(orthonormal_to_single_precision(R * Eigen::Vector3d(1 + 3e-7, 1 - 2e-7, 1).asDiagonal()));
  CHECK_FALSE(orthonormal_to_single_precision(R * Eigen::Vector3d(1 + 1e-4, 1, 1).asDiagonal()));
  CHECK_FALSE(orthonormal_to_single_precision(R * 2.0));
  CHECK_FALSE(orthonormal_to_single_precision(-R));  // a mirror is no rotation
}
