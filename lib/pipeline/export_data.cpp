#include "pipeline/export_data.hpp"

#include "core/error.hpp"
#include "pipeline/job_checks.hpp"
#include "pipeline/job_kinds.hpp"

namespace deform {

void export_job_data(const Job& job, StageCache& cache, const ExportRequest& request) {
  const JobKind& kind = job_kind(job);
  // Before any stage runs: a refused output costs nothing.
  check_export_output(job, request.path, "export -o");
  std::string offered;
  for (const JobExport& e : kind.exports) {
    if (request.what == e.what) return e.write(job, cache, request);
    offered += (offered.empty() ? "" : ", ") + std::string(e.what);
  }
  throw JobError(job.file, "/kind", "export " + request.what + ": a " + job.kind + " job has no " + request.what +
                                        " (it exports: " + offered + ")");
}

}  // namespace deform
