// The table of job kinds: one row per family (thesis chapter 2: skeletal; chapters 3-4: planar).
#include "pipeline/job_kinds.hpp"

#include "core/error.hpp"
#include "planar_job/planar_kind.hpp"
#include "planar_job/planar_pictures.hpp"
#include "planar_job/planar_pipeline.hpp"
#include "skeletal_job/skeletal_kind.hpp"
#include "skeletal_job/skeletal_pipeline.hpp"
#include "skeletal_job/skeletal_validate.hpp"

namespace deform {

const JobKind& job_kind(const Job& job) {
  static const std::vector<JobKind> kinds = {
      {"skeletal", skeletal_job_frames, skeletal_frame_span, skeletal_sequence_layout, skeletal_input_files, skeletal_has_anchors_stage,
       prepare_skeletal, validate_skeletal, {{"weights", export_skeletal_weights}, {"anchors", export_skeletal_anchors}, {"rest", export_skeletal_rest}},
       skeletal_preview_scene, {{"influence", skeletal_influence_values}}, nullptr},
      {"planar", planar_job_frames, planar_frame_span, planar_sequence_layout, planar_input_files, planar_has_anchors_stage, prepare_planar,
       validate_planar,
       {{"coords", export_planar_coords, planar_coords_writes_folder},
        {"derivative", export_planar_derivative, [](const ExportRequest&) { return true; }}},
       planar_preview_scene, {}, planar_preview_rest},
  };
  for (const JobKind& k : kinds)
    if (job.kind == k.name) return k;
  throw InternalError("job_kind", "job kind '" + job.kind + "' has no row in the table of job kinds");
}

}  // namespace deform
