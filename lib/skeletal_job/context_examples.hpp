#pragma once
// The context method's own job fields (thesis 2.3.3-2.4): the example shapes with their poses and
// the anchor budget, read by its unit (skeletal_method_context.cpp); and the examples loaded and
// checked against the rig, the same code for `validate` and for the anchors stage.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "job/json_reader.hpp"
#include "skeletal_job/skeletal_inputs.hpp"

namespace deform {

struct ExampleSpec {
  std::string mesh;           ///< example mesh (rest connectivity, new positions)
  std::string pose;           ///< its pose as a DMAT of #B quaternions; empty if `rotations` is given
  Eigen::MatrixXd rotations;  ///< or inline: #B by 3 relative rotation vectors in DEGREES
};

/// The fields "examples" and "anchors" of a context job.
struct ContextSpec {
  std::string file;                  ///< the job file, for messages
  std::vector<ExampleSpec> examples;  ///< at least one
  double anchor_fraction = 0.02;     ///< compact examples (section 2.4): share of the faces as anchors
  int anchor_count = 0;              ///< or an exact anchor count (> 0 overrides the fraction)
  double anchor_tolerance = 0;       ///< > 0: also stop at this relative field error (anchor_selection.hpp);
                                     ///< given alone, the fraction becomes 1 (no budget but every face)
};

/// Read "examples" (required) alone: what the psd method takes (its `anchors` stays unread, so
/// refused).
/// @param top     the job object
/// @param job     the job (its folder resolves the example paths)
/// @param method  the method's name, for the message when "examples" is missing
/// @throws JobError naming the field
ContextSpec read_example_spec(const JsonObject& top, const Job& job, const std::string& method);

/// Read "examples" (required) and "anchors" (optional) from the job object.
/// @param top  the job object (the method's fields are taken from it)
/// @param job  the job (its folder resolves the example paths)
/// @throws JobError naming the field
ContextSpec read_context_spec(const JsonObject& top, const Job& job);

/// The files the examples read (each example's mesh and, if given, its pose file), in example order:
/// a method's input_files for validate, plan and the output-path checks.
std::vector<std::string> example_input_files(const ContextSpec& spec);

/// The anchor budget: "count", or "fraction" of the faces (at least 1, at most #F).
int anchor_budget(const ContextSpec& spec, int faces);

/// One example as the anchors stage uses it.
struct LoadedExample {
  Eigen::MatrixXd V;        ///< #V by 3 example positions
  Eigen::MatrixXd rotvecs;  ///< #B by 3 relative rotation vectors (radians)
  std::vector<Eigen::Quaterniond> quats;  ///< #B relative rotations
};

/// Load and check every example, in job order: vertex count and faces against the rest mesh, the
/// pose file and its bone count, a pose equal to the rest pose, degenerate example faces; messages
/// name the file and the example's JSON path.
/// @param in  the job's loaded inputs (rest mesh, skeleton)
/// @throws JobError / InputError (exit 2)
std::vector<LoadedExample> load_context_examples(const ContextSpec& spec, const SkeletalInputs& in);

/// " (job.json: /examples/i/mesh)": which example a file's message is about (one file may serve several).
std::string example_path(const ContextSpec& spec, size_t index, const char* field);

}  // namespace deform
