#pragma once
// The table of job kinds: how the driver (run, validate, export, the farm plan) reaches the two job
// families without knowing them. A kind answers for its jobs: frames, input files, stages, checks,
// the stages themselves, and the data `deform export` can write.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// `deform export WHAT`: one thing a kind can write.
struct JobExport {
  const char* what;  ///< the name on the command line
  void (*write)(const Job& job, StageCache& cache, const ExportRequest& request);
  /// Whether the request's -o names a folder of pictures rather than one file (null: always a file).
  bool (*writes_folder)(const ExportRequest& request) = nullptr;
};

/// `deform preview --colour-by NAME[:ARG]`: a per-vertex field a kind offers.
struct JobPreviewField {
  const char* name;  ///< the name on the command line
  /// #V values for the rest mesh's vertices; `arg` the text after the colon ("" if none).
  /// @throws InputError naming `--colour-by` for a bad arg
  Eigen::VectorXd (*values)(const Job& job, StageCache& cache, const std::string& arg);
};

struct JobKind {
  const char* name;  ///< the job's "kind"
  /// Every frame the job defines; reads the method's fields (refusing unknown ones).
  std::vector<int> (*frames)(const Job& job);
  /// The first and last frame, without listing them (a ramp of 1e9 frames costs nothing).
  std::pair<int, int> (*frame_span)(const Job& job);
  /// The sequence file's frame rate and texture coordinates (output.gltf, export gltf).
  SequenceLayout (*sequence_layout)(const Job& job);
  /// The input files besides the job file (absolute).
  std::vector<std::string> (*input_files)(const Job& job);
  /// Whether the job has an anchors stage between precompute and solve.
  bool (*has_anchors_stage)(const Job& job);
  /// Runs the stages up to `last`, using the cache.
  PreparedJob (*prepare)(const Job& job, StageCache& cache, Stage last);
  /// `deform validate`'s checks and figures of the kind; warnings into the list.
  nlohmann::json (*validate)(const Job& job, nlohmann::json& warnings);
  std::vector<JobExport> exports;
  /// `deform preview`: the rest mesh (or box) the camera frames, and the source texture.
  PreviewScene (*preview_scene)(const Job& job);
  /// `deform preview --colour-by`: the kind's own per-vertex fields (the mesh-only ones are the driver's).
  std::vector<JobPreviewField> preview_fields;
  /// `deform preview` of a kind whose frames are planar maps of a rest triangulation (planar): that
  /// triangulation, from the precompute stage (cached); null for a kind whose frames are none.
  PlanarPreviewRest (*preview_planar_rest)(const Job& job, StageCache& cache);
};

/// The kind of a parsed job. @throws InternalError for a kind the parser would not have accepted
const JobKind& job_kind(const Job& job);

}  // namespace deform
