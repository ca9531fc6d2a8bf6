// The context method's own fields and its examples, loaded and checked (context_examples.hpp).
#include "skeletal_job/context_examples.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "job/input_path.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/rotation_keys.hpp"

namespace deform {
namespace {

Eigen::Vector3d vec3(const JsonValue& v) {
  const auto n = v.as_numbers(3);
  return Eigen::Vector3d(n[0], n[1], n[2]);
}

ExampleSpec read_example(const JsonValue& e, const Job& job) {
  JsonObject eo(e);
  ExampleSpec spec;
  spec.mesh = input_path(eo.get("mesh"), job);
  const JsonValue pose = eo.get("pose");
  if (pose.is_string()) {
    spec.pose = input_path(pose, job);
  } else {
    // Inline rotation vectors (degrees), one per bone: poses a quaternion DMAT cannot express.
    const auto rows = pose.elements();
    if (rows.empty()) pose.fail("expected a DMAT file or a list of rotation vectors, one per bone");
    spec.rotations.resize(static_cast<Eigen::Index>(rows.size()), 3);
    for (size_t i = 0; i < rows.size(); ++i) spec.rotations.row(static_cast<Eigen::Index>(i)) = vec3(rows[i]).transpose();
  }
  eo.finish();
  return spec;
}

void read_anchors(const JsonValue& an, ContextSpec& spec) {
  JsonObject ao(an);
  const auto fraction = ao.find("fraction");
  const auto count = ao.find("count");
  if (fraction && count) an.fail("give \"fraction\" or \"count\", not both");
  if (fraction) {
    spec.anchor_fraction = fraction->as_number();
    if (!(spec.anchor_fraction > 0 && spec.anchor_fraction <= 1)) fraction->fail("expected a fraction in (0, 1]");
  }
  if (count) {
    spec.anchor_count = count->as_int();
    if (spec.anchor_count < 1) count->fail("expected an anchor count >= 1");
  }
  // A tolerance on the relative RMS field error (relative_field_error, skinning/anchor_selection.hpp);
  // with a budget the selection stops at whichever comes first, alone it may use every face.
  if (const auto tolerance = ao.find("tolerance")) {
    spec.anchor_tolerance = tolerance->as_number();
    if (!(spec.anchor_tolerance > 0 && spec.anchor_tolerance < 1))
      tolerance->fail("expected a relative field error in (0, 1)");
    if (!fraction && !count) spec.anchor_fraction = 1.0;
  }
  ao.finish();
}

/// Runs `read`, adding the job's JSON path to an input error from the file it reads.
template <class Read>
auto at_example_path(const std::string& where, Read&& read) {
  try {
    return read();
  } catch (const InputError& e) {
    throw InputError("", e.what() + where);  // e.what() already names the file
  }
}

LoadedExample load_example(const ContextSpec& context, size_t index, const SkeletalInputs& in) {
  const ExampleSpec& spec = context.examples[index];
  const std::string where = "/examples/" + std::to_string(index);
  const std::string mesh_at = example_path(context, index, "mesh"), pose_at = example_path(context, index, "pose");
  const int bones = in.skeleton.bone_count();
  LoadedExample ex;
  const TriMesh m = at_example_path(mesh_at, [&] { return read_mesh(spec.mesh); });
  if (m.V.rows() != in.rest.V.rows())
    throw InputError(spec.mesh, "the example has " + std::to_string(m.V.rows()) + " vertices; the rest mesh has " +
                                    std::to_string(in.rest.V.rows()) + " (an example is the rest mesh moved)" + mesh_at);
  if (m.F.rows() != in.rest.F.rows() || m.F != in.rest.F)
    throw InputError(spec.mesh, "the example's faces differ from the rest mesh's (an example must keep the rest "
                                "connectivity, face by face)" + mesh_at);
  ex.V = m.V;
  if (!spec.pose.empty()) {
    at_example_path(pose_at, [&] {
      const Eigen::MatrixXd rows = read_dmat(spec.pose);
      const int frames = pose_frame_count(rows, bones, spec.pose);
      if (frames != 1)
        throw InputError(spec.pose, "an example pose is one quaternion per bone (" + std::to_string(bones) +
                                        " rows); this file holds " + std::to_string(rows.rows()));
      std::vector<int> normalised;
      ex.quats = pose_frame(rows, bones, 0, &normalised, spec.pose);
      return 0;
    });
    ex.rotvecs.resize(bones, 3);
    for (int b = 0; b < bones; ++b) ex.rotvecs.row(b) = rotation_vector_from_quaternion(ex.quats[b]).transpose();
  } else {
    if (static_cast<int>(spec.rotations.rows()) != bones)
      throw JobError(context.file, where + "/pose", "gives " + std::to_string(spec.rotations.rows()) +
                                                    " rotation vectors; the skeleton has " + std::to_string(bones) + " bones");
    ex.rotvecs = spec.rotations * (kPi / 180.0);  // the job gives degrees
    ex.quats = quaternions_from_rotation_vectors(ex.rotvecs);
  }
  if (ex.rotvecs.cwiseAbs().maxCoeff() < 1e-6)
    throw JobError(context.file, where + "/pose", "example " + std::to_string(index) +
                                                  " is posed at the rest pose (every bone rotation below 1e-6 rad); the "
                                                  "rest pose is already example 0, so this example adds nothing");
  check_example_faces(ex.V, in.rest.F, spec.mesh, mesh_at);
  return ex;
}

}  // namespace

ContextSpec read_example_spec(const JsonObject& top, const Job& job, const std::string& method) {
  ContextSpec spec;
  spec.file = job.file;
  const auto ex = top.find("examples");
  if (!ex) top.get("method").fail("the " + method + " method needs \"examples\"");
  for (const JsonValue& e : ex->elements()) spec.examples.push_back(read_example(e, job));
  if (spec.examples.empty()) ex->fail("expected at least one example");
  return spec;
}

ContextSpec read_context_spec(const JsonObject& top, const Job& job) {
  ContextSpec spec = read_example_spec(top, job, "context");
  if (auto an = top.find("anchors")) read_anchors(*an, spec);
  return spec;
}

int anchor_budget(const ContextSpec& spec, int faces) {
  const long n = spec.anchor_count > 0 ? spec.anchor_count : std::lround(spec.anchor_fraction * faces);
  return static_cast<int>(std::clamp<long>(n, 1, faces));
}

std::vector<LoadedExample> load_context_examples(const ContextSpec& spec, const SkeletalInputs& in) {
  std::vector<LoadedExample> loaded;
  for (size_t i = 0; i < spec.examples.size(); ++i) loaded.push_back(load_example(spec, i, in));
  return loaded;
}

/// " (job.json: /examples/i/mesh)": which example a file's message is about (one file may serve several).
std::string example_path(const ContextSpec& spec, size_t index, const char* field) {
  return " (" + spec.file + ": /examples/" + std::to_string(index) + "/" + field + ")";
}

std::vector<std::string> example_input_files(const ContextSpec& spec) {
  std::vector<std::string> files;
  for (const ExampleSpec& e : spec.examples)
    for (const std::string& f : {e.mesh, e.pose})
      if (!f.empty()) files.push_back(f);
  return files;
}

}  // namespace deform
