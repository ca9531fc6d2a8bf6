#include "pipeline/export_data.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "pipeline/gltf_output.hpp"
#include "pipeline/run_job.hpp"
#include "pipeline/job_checks.hpp"
#include "pipeline/job_kinds.hpp"

namespace deform {

void export_job_data(const Job& job, StageCache& cache, const ExportRequest& request) {
  const JobKind& kind = job_kind(job);
  if (request.what == "gltf") {
    // Before any stage runs: a refused output costs nothing.
    check_export_output(job, request.path, "export -o");
    // Every kind's frames: the written frame meshes as one .glb (the farm's assembly step).
    if (job.output.mesh.empty()) throw JobError(job.file, "/output", "export gltf reads the frame meshes: the job writes none");
    RunOptions frames;
    frames.frames = request.frames;
    std::vector<int> list = resolve_frames(job, frames);
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    if (list.empty()) throw JobError(job.file, "/frames", "export gltf: no frame to write");
    return write_job_gltf(job, list, nullptr, request.path);
  }
  std::string offered;
  for (const JobExport& e : kind.exports) {
    if (request.what != e.what) continue;
    if (e.writes_folder && e.writes_folder(request)) check_export_folder(job, request.path, "export -o");
    else check_export_output(job, request.path, "export -o");
    return e.write(job, cache, request);
    offered += (offered.empty() ? "" : ", ") + std::string(e.what);
  }
  throw JobError(job.file, "/kind", "export " + request.what + ": a " + job.kind + " job has no " + request.what +
                                        " (it exports: " + offered + ")");
}

}  // namespace deform
