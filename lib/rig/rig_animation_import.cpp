// Assimp animations to RigAnimation (rig_animation_import.hpp).
#include "rig/rig_animation_import.hpp"

#include <cmath>

#include "core/error.hpp"

namespace deform {

namespace {

RigBehaviour behaviour(aiAnimBehaviour b) { return b == aiAnimBehaviour_REPEAT ? RigBehaviour::kRepeat : RigBehaviour::kConstant; }

std::string where(const aiAnimation* a, const aiNodeAnim* c, const char* what) {
  return "animation '" + std::string(a->mName.C_Str()) + "', node '" + c->mNodeName.C_Str() + "', " + what + " keys";
}

/// Append a key, keeping times strictly increasing: a key at the previous key's time replaces it.
template <class Keys, class Value>
void push_key(Keys& keys, double t, const Value& v, const std::string& source, const std::string& what) {
  if (!std::isfinite(t)) throw InputError(source, what + ": a key time is not finite");
  if (!keys.time.empty() && t <= keys.time.back()) {
    if (t < keys.time.back()) throw InputError(source, what + ": key times go backwards");
    keys.value.back() = v;
    return;
  }
  keys.time.push_back(t);
  keys.value.push_back(v);
}

void vector_keys(const aiVectorKey* k, unsigned n, RigVectorKeys& out, const std::string& source, const std::string& what) {
  for (unsigned i = 0; i < n; ++i) {
    const Eigen::Vector3d v(k[i].mValue.x, k[i].mValue.y, k[i].mValue.z);
    if (!v.allFinite()) throw InputError(source, what + ": key " + std::to_string(i) + " is not finite");
    push_key(out, k[i].mTime, v, source, what);
  }
}

void quat_keys(const aiQuatKey* k, unsigned n, RigQuatKeys& out, const std::string& source, const std::string& what) {
  for (unsigned i = 0; i < n; ++i) {
    Eigen::Quaterniond q(k[i].mValue.w, k[i].mValue.x, k[i].mValue.y, k[i].mValue.z);
    if (!q.coeffs().allFinite() || q.norm() < 1e-12)
      throw InputError(source, what + ": key " + std::to_string(i) + " is not finite or not a rotation");
    push_key(out, k[i].mTime, q.normalized(), source, what);
  }
}

RigAnimation import_one(const aiAnimation* a, const RigSceneIndex& ix, bool fbx, std::vector<std::string>& warnings,
                        const std::string& source) {
  RigAnimation out;
  out.name = a->mName.C_Str();
  out.duration_ticks = a->mDuration;
  out.ticks_per_second = a->mTicksPerSecond > 0 ? a->mTicksPerSecond : 25.0;
  if (!std::isfinite(out.duration_ticks) || !std::isfinite(out.ticks_per_second))
    throw InputError(source, "animation '" + out.name + "' has a duration or tick rate that is not finite");
  if (fbx && a->mTicksPerSecond > 0) out.frame_rate = a->mTicksPerSecond;
  for (unsigned c = 0; c < a->mNumChannels; ++c) {
    const aiNodeAnim* ch = a->mChannels[c];
    RigChannel rc;
    rc.node = find_node(ix.nodes, ch->mNodeName.C_Str());
    if (rc.node < 0) {
      warnings.push_back("animation '" + out.name + "' moves node '" + ch->mNodeName.C_Str() + "', which does not exist; ignored");
      continue;
    }
    vector_keys(ch->mPositionKeys, ch->mNumPositionKeys, rc.position, source, where(a, ch, "position"));
    quat_keys(ch->mRotationKeys, ch->mNumRotationKeys, rc.rotation, source, where(a, ch, "rotation"));
    vector_keys(ch->mScalingKeys, ch->mNumScalingKeys, rc.scaling, source, where(a, ch, "scaling"));
    rc.pre = behaviour(ch->mPreState);
    rc.post = behaviour(ch->mPostState);
    out.channels.push_back(std::move(rc));
  }
  return out;
}

}  // namespace

std::vector<RigAnimation> import_animations(const aiScene& scene, const RigSceneIndex& ix, bool fbx,
                                            std::vector<std::string>& warnings, const std::string& source) {
  std::vector<RigAnimation> out;
  for (unsigned a = 0; a < scene.mNumAnimations; ++a) out.push_back(import_one(scene.mAnimations[a], ix, fbx, warnings, source));
  return out;
}

}  // namespace deform
