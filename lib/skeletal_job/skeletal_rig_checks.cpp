// The checks of a skeletal rig that the precompute and validate share (skeletal_rig_checks.hpp).
#include "skeletal_job/skeletal_rig_checks.hpp"

#include "core/error.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/mesh_components.hpp"

namespace deform {

int check_skeletal_rig(const Job& job, const SkeletalInputs& in) {
  const int bones = in.skeleton.bone_count();
  const std::string source = job.skeletal.handles.empty() ? job.file : job.skeletal.handles;
  const int nv = static_cast<int>(in.rest.V.rows());
  const Eigen::VectorXi comp = vertex_components(in.rest.F, nv);
  const int ncomp = nv ? comp.maxCoeff() + 1 : 0;
  std::vector<int> first(ncomp, -1), size(ncomp, 0);
  std::vector<char> reached(ncomp, 0), pinned(ncomp, 0);
  for (int v = 0; v < nv; ++v) {
    if (in.handles(v) >= 0) reached[comp(v)] = 1;
    if (first[comp(v)] < 0) first[comp(v)] = v;
    ++size[comp(v)];
  }
  auto part = [&](int c) {
    return "connected component " + std::to_string(c) + " of the mesh (" + std::to_string(size[c]) +
           " vertices, first vertex " + std::to_string(first[c]) + ")";
  };
  // In the precompute's order: the fields (every part needs a handle), then the root, then the pins.
  for (int c = 0; c < ncomp; ++c)
    if (!reached[c]) throw InputError(source, part(c) + " holds no handle vertex: its influence fields are undefined");
  int root = job.skeletal.root;
  if (root >= bones)
    throw JobError(job.file, "/root", "bone " + std::to_string(root) + " does not exist; the skeleton has " +
                                          std::to_string(bones) + " bones");
  if (root >= 0 && !(in.handles.array() == root).any())
    throw JobError(job.file, "/root", "root bone " + std::to_string(root) + " has no handle vertex to pin");
  if (root < 0) {
    try {
      root = default_root_bone(in.skeleton.bone_parent, in.handles);
    } catch (const Error& e) {
      throw InputError(source, e.what());
    }
  }
  for (int v = 0; v < nv; ++v)
    if (in.handles(v) == root) pinned[comp(v)] = 1;
  for (int c = 0; c < ncomp; ++c)
    if (!pinned[c])
      throw InputError(source, part(c) + " holds no vertex of the root bone " + std::to_string(root) +
                                   "'s handle: the Poisson stitching cannot pin it");
  return root;
}

}  // namespace deform
