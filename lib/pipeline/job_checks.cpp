#include "pipeline/job_checks.hpp"

#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/output_pattern.hpp"
#include "pipeline/prepared_job.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/mesh_components.hpp"

namespace fs = std::filesystem;

namespace deform {
namespace {

// The path with `.`/`..` and symbolic links of its existing part resolved, so that `out/../rest.obj`
// and a link to the rest mesh are recognised as the rest mesh.
std::string resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  return p.string();
}

}  // namespace

std::vector<std::string> job_input_files(const Job& job) {
  std::vector<std::string> files{job.file};
  auto add = [&](const std::string& f) {
    if (!f.empty()) files.push_back(f);
  };
  if (job.kind == "skeletal") {
    const SkeletalJob& s = job.skeletal;
    add(s.rest);
    add(s.skeleton);
    add(s.handles);
    add(s.pose_dmat);
    for (const ExampleSpec& e : s.examples) {
      add(e.mesh);
      add(e.pose);
    }
  } else {
    add(job.planar.image);
    add(job.planar.mesh);
    add(job.planar.cage_obj);
  }
  return files;
}

void check_job_outputs(const Job& job, const std::vector<int>& frames, const std::string& report) {
  // Two frames writing one file would race on a farm; refuse a pattern without a frame token.
  if (frames.size() > 1) {
    for (const std::string& p : {job.output.mesh, job.output.image})
      if (!p.empty() && !has_frame_token(p))
        throw JobError(job.file, "/output", "pattern '" + p + "' has no frame token (#, @ or %04d) but " +
                                                std::to_string(frames.size()) + " frames are requested");
  }
  std::map<std::string, std::string> inputs;  // resolved path -> as named in the job
  for (const std::string& f : job_input_files(job)) inputs.emplace(resolved(f), f);
  auto refuse_input = [&](const std::string& output, const std::string& field) {
    auto it = inputs.find(resolved(output));
    if (it != inputs.end())
      throw JobError(job.file, field, "the output " + output + " is the input " + it->second +
                                          ": the run would overwrite it");
  };
  if (!report.empty()) refuse_input(report, "/output/report");
  // A pattern without a token names one file; with one, at most every frame once (frames are few).
  for (const auto& [pattern, field] : {std::pair<std::string, const char*>{job.output.mesh, "/output/mesh"},
                                       std::pair<std::string, const char*>{job.output.image, "/output/image"}}) {
    if (pattern.empty()) continue;
    if (!has_frame_token(pattern) || frames.empty()) {
      refuse_input(pattern, field);
      continue;
    }
    for (int f : frames) refuse_input(expand_frame_pattern(pattern, f), field);
  }
}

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
