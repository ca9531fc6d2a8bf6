// The fields every `"kind": "skeletal"` job has (thesis chapter 2); the method's own are its unit's.
#include "job/job.hpp"
#include "job/input_path.hpp"
#include "job/parse_skeletal.hpp"

namespace deform {
namespace {

Eigen::Vector3d vec3(const JsonValue& v) {
  const auto n = v.as_numbers(3);
  return Eigen::Vector3d(n[0], n[1], n[2]);
}

void parse_selectors(const JsonValue& v, SkeletalJob& s) {
  for (const JsonValue& e : v.elements()) {
    JsonObject o(e);
    SelectorSpec sel;
    sel.json_path = e.path();
    sel.bone = o.get("bone").as_int();
    if (sel.bone < 0) o.get("bone").fail("expected a bone index >= 0");
    const auto sphere = o.find("sphere");
    const auto box = o.find("box");
    if (bool(sphere) == bool(box)) e.fail("give exactly one of \"sphere\" or \"box\"");
    if (sphere) {
      JsonObject so(*sphere);
      sel.shape = "sphere";
      sel.center = vec3(so.get("center"));
      sel.radius = so.get("radius").as_number();
      if (sel.radius <= 0) so.get("radius").fail("expected a positive radius");
      so.finish();
    } else {
      JsonObject bo(*box);
      sel.shape = "box";
      sel.min = vec3(bo.get("min"));
      sel.max = vec3(bo.get("max"));
      if ((sel.max.array() < sel.min.array()).any()) bo.get("max").fail("is below \"min\" in some coordinate");
      bo.finish();
    }
    o.finish();
    s.selectors.push_back(sel);
  }
  if (s.selectors.empty()) v.fail("expected at least one handle selector");
}

/// A bone index from a key of a per-bone object ("3").
int bone_index(const std::string& key, const JsonValue& value) {
  size_t used = 0;
  int idx = -1;
  try {
    idx = std::stoi(key, &used);
  } catch (...) {
  }
  if (idx < 0 || used != key.size()) value.fail("bone keys are 0-based bone indices");
  return idx;
}

/// Per-bone values of a key: a list (bone i = entry i) or an object by 0-based bone index.
template <class Read>
void per_bone(const JsonValue& v, std::vector<int>& bones, std::vector<Eigen::Vector3d>& values, Read read) {
  if (v.is_array()) {
    int i = 0;
    for (const JsonValue& e : v.elements()) {
      bones.push_back(i++);
      values.push_back(read(e));
    }
    return;
  }
  JsonObject o(v);
  for (auto it = v.raw().begin(); it != v.raw().end(); ++it) {
    const JsonValue e = *o.find(it.key());
    bones.push_back(bone_index(it.key(), e));
    values.push_back(read(e));
  }
  o.finish();
}

/// A scale: a number (uniform) or [sx, sy, sz], each positive and finite.
Eigen::Vector3d scale3(const JsonValue& e) {
  const Eigen::Vector3d k = e.raw().is_number() ? Eigen::Vector3d::Constant(e.as_number()) : vec3(e);
  if (!(k.array() > 0).all()) e.fail("expected a positive finite scale (a number or [sx, sy, sz])");
  return k;
}

KeyInterpolation interpolation_of(const JsonValue& v) {
  KeyInterpolation m;
  if (!parse_key_interpolation(v.as_string(), m))
    v.fail("expected " + std::string(key_interpolation_names()) + ", found \"" + v.as_string() + "\"");
  return m;
}

/// A key's translations, scales and interpolation (beyond its rotations).
void parse_key_extras(const JsonObject& ko, PoseKey& k) {
  if (const auto t = ko.find("translations")) per_bone(*t, k.translation_bones, k.translations, vec3);
  if (const auto sc = ko.find("scales")) per_bone(*sc, k.scale_bones, k.scales, scale3);
  if (const auto m = ko.find("interpolation")) {
    k.has_interpolation = true;
    k.interpolation = interpolation_of(*m);
  }
}

void parse_poses(const JsonValue& v, const Job& job, SkeletalJob& s) {
  JsonObject o(v);
  const auto dmat = o.find("dmat");
  const auto keys = o.find("keys");
  if (bool(dmat) == bool(keys)) v.fail("give exactly one of \"dmat\" (quaternions) or \"keys\" (rotation vectors)");
  if (dmat) {
    s.pose_dmat = input_path(*dmat, job);
    s.pose_ramp = o.get_int("ramp", 0);
    if (s.pose_ramp < 0) o.get("ramp").fail("expected a frame count >= 0");
    s.first_frame = o.get_int("first_frame", 1);
  } else {
    int last = 0;
    for (const JsonValue& e : keys->elements()) {
      JsonObject ko(e);
      PoseKey k;
      k.json_path = e.path();
      k.frame = ko.get("frame").as_int();
      if (!s.keys.empty() && k.frame <= last) ko.get("frame").fail("key frames must increase");
      last = k.frame;
      const auto rot = ko.find("rotations");
      const auto bones = ko.find("bones");
      if (rot && bones) e.fail("give \"rotations\" (one per bone) or \"bones\" (by index), not both");
      if (rot) {
        int i = 0;
        for (const JsonValue& r : rot->elements()) {
          k.bones.push_back(i++);
          k.rotations.push_back(vec3(r));
        }
      } else if (bones) {
        JsonObject bo(*bones);
        for (auto it = bones->raw().begin(); it != bones->raw().end(); ++it) {
          const JsonValue r = *bo.find(it.key());
          size_t used = 0;
          int idx = -1;
          try {
            idx = std::stoi(it.key(), &used);
          } catch (...) {
          }
          if (idx < 0 || used != it.key().size()) r.fail("bone keys are 0-based bone indices");
          k.bones.push_back(idx);
          k.rotations.push_back(vec3(r));
        }
        bo.finish();
      }
      parse_key_extras(ko, k);
      ko.finish();
      s.keys.push_back(std::move(k));
    }
    if (s.keys.empty()) keys->fail("expected at least one key");
  }
  o.finish();
}

void parse_classic(const JsonObject& top, Job& job) {
  SkeletalJob& s = job.skeletal;
  s.rest = input_path(top.get("rest"), job);
  s.repair = top.get_bool("repair", false);
  const JsonValue sk = top.get("skeleton");
  if (sk.is_string()) {
    s.skeleton = input_path(sk, job);
  } else {
    JsonObject so(sk);
    const JsonValue joints = so.get("joints");
    for (const JsonValue& e : joints.elements()) {
      JsonObject jo(e);
      JointSpec js;
      js.position = vec3(jo.get("position"));
      js.parent = jo.get_int("parent", -1);
      if (js.parent < -1 || js.parent >= static_cast<int>(joints.size()) || js.parent == static_cast<int>(s.joints.size()))
        jo.get("parent").fail("expected -1 or the index of another joint");
      jo.finish();
      s.joints.push_back(js);
    }
    if (s.joints.size() < 2) joints.fail("expected at least two joints (one bone)");
    so.finish();
  }
  const JsonValue h = top.get("handles");
  if (h.is_string()) s.handles = input_path(h, job);
  else parse_selectors(h, s);
  parse_poses(top.get("poses"), job, s);
  if (const auto m = top.find("interpolation")) {
    if (!s.pose_dmat.empty()) m->fail("interpolates pose keys; DMAT poses give one pose per frame");
    s.interpolation = interpolation_of(*m);
  }
}

/// A rig job's fields (issue 16): the rig file and what to take from it. rest, skeleton and poses
/// come from the file and may not be given; handles (selectors or a DMAT) may override the rule
/// that derives them from the weights.
void parse_rig(const JsonObject& top, Job& job) {
  SkeletalJob& s = job.skeletal;
  s.rig = input_path(top.get("rig"), job);
  s.repair = top.get_bool("repair", false);
  for (const char* f : {"rest", "skeleton", "poses"})
    if (top.find(f)) top.get(f).fail(std::string("a rig job takes its ") + f + " from \"rig\"; remove this field");
  s.rig_mesh = top.get_string("rig_mesh", "");
  if (const auto a = top.find("animation")) {
    if (a->is_string()) s.animation = a->as_string();
    else {
      const int i = a->as_int();
      if (i < 0) a->fail("expected an animation index >= 0 or a name");
      s.animation = std::to_string(i);
    }
  }
  s.weights = top.get_choice("weights", {"harmonic", "asset"}, "harmonic");
  if (const auto h = top.find("handles")) {
    if (h->is_string()) s.handles = input_path(*h, job);
    else parse_selectors(*h, s);
  }
}

}  // namespace

void parse_skeletal(const JsonObject& top, Job& job) {
  SkeletalJob& s = job.skeletal;
  if (top.find("rig")) {
    parse_rig(top, job);
  } else {
    parse_classic(top, job);
  }
  // The name is checked against the registry of methods by make_skeletal_method.
  s.method = top.get_string("method", "poisson");
  s.pin = top.get_choice("pin", {"translation", "root-handle", "all-handles"}, "translation");
  s.root = top.get_int("root", -1);
  if (s.root < -1) top.get("root").fail("expected a bone index >= 0");
  s.cutoff = top.get_number("cutoff", 0.95);
  if (!(s.cutoff > 0 && s.cutoff <= 1)) top.get("cutoff").fail("expected a cut-off in (0, 1]");
}

}  // namespace deform
