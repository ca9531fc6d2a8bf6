// The checks of a skeletal rig that the precompute and validate share (skeletal_rig_checks.hpp).
#include "skeletal_job/skeletal_rig_checks.hpp"

#include "core/error.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/mesh_components.hpp"
#include "skeletal_job/skeletal_methods.hpp"

namespace deform {

int check_skeletal_rig(const Job& job, const SkeletalInputs& in) {
  const int bones = in.skeleton.bone_count();
  const std::string source = job.skeletal.handles.empty() ? job.file : job.skeletal.handles;
  const int nv = static_cast<int>(in.rest.V.rows());
  const ComponentTable parts = component_table(in.rest.F, nv);
  // In the precompute's order: the fields (every part needs a handle), then the root, then the pins.
  require_handle_in_every_component(parts, in.handles, source);
  int root = job.skeletal.root;
  if (root >= bones)
    throw JobError(job.file, "/root", "bone " + std::to_string(root) + " does not exist; the skeleton has " +
                                          std::to_string(bones) + " bones");
  if (root >= 0 && !(in.handles.array() == root).any())
    throw JobError(job.file, "/root", "root bone " + std::to_string(root) + " has no handle vertex to pin");
  const bool rig = !job.skeletal.rig.empty();
  // A rig job whose method does not stitch (lbs, dqs) needs no pin: its parts follow their bones.
  if (rig && make_skeletal_method(job)->system() != SkeletalSystem::kPoissonStitch) return root;
  if (root < 0 && rig) {
    // A rig's root joints often carry no handle (a hip bone shared by the legs): the first bone in
    // parents-first order that has a handle vertex is the root the pins follow.
    for (int i = 0; i < bones && root < 0; ++i)
      if ((in.handles.array() == in.skeleton.order(i)).any()) root = in.skeleton.order(i);
  }
  if (root < 0) {
    try {
      root = default_root_bone(in.skeleton.bone_parent, in.handles);
    } catch (const Error& e) {
      throw InputError(source, e.what());
    }
  }
  // A rig job's character is several meshes and parts: a part without a root-handle vertex is
  // pinned by its own dominant bone's handle (stitch_pins, poisson_pins.hpp), never refused. Every
  // part holds a handle vertex (checked above), so every part gets pins.
  if (rig) return root;
  // pin all-handles pins every handle vertex by its own bone: every part holds one (checked above).
  if (job.skeletal.pin == "all-handles") return root;
  std::vector<char> pinned(parts.count(), 0);
  for (int v = 0; v < nv; ++v)
    if (in.handles(v) == root) pinned[parts.id(v)] = 1;
  for (int c = 0; c < parts.count(); ++c)
    if (!pinned[c])
      throw InputError(source, parts.describe(c) + " holds no vertex of the root bone " + std::to_string(root) +
                                   "'s handle: the Poisson stitching cannot pin it");
  return root;
}

}  // namespace deform
