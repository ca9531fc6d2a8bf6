#pragma once
// The checks `run` makes before its first frame, shared with `validate` so that `validate` exit 0
// means `run` will not refuse the job (issue 10's adversarial pass).
#include <string>
#include <vector>

#include "job/job.hpp"

namespace deform {

/// Refuse outputs that would go wrong on a farm: several frames into a pattern without a frame token
/// (they would overwrite one file), an output (any frame's mesh or image, the .glb, the report) that
/// resolves to one of the job's inputs (the job file, rest mesh, skeleton, handles, poses, image,
/// cage, mesh), which the run would overwrite, and one that exists and is not a regular file (a
/// FIFO, a device node, a folder), which the atomic rename would replace.
///
/// @param job     a parsed job
/// @param frames  the frames the run solves
/// @param report  the report path the run writes (after any override); empty = none
/// @throws JobError (exit 2) naming /output
void check_job_outputs(const Job& job, const std::vector<int>& frames, const std::string& report);

/// Refuse the output of `deform export ... -o PATH` as check_job_outputs refuses a run's: one of the
/// job's inputs, or an existing path that is not a regular file.
///
/// @param option  how the command line named it, e.g. "export -o"
/// @throws InputError (exit 2) naming the option, the path and the job
void check_export_output(const Job& job, const std::string& path, const std::string& option);

/// The same for an export that writes pictures into the folder `path`: refused when something
/// other than a folder is there, or the path is one of the job's inputs.
/// @throws InputError (exit 2) naming the option, the path and the job
void check_export_folder(const Job& job, const std::string& path, const std::string& option);

/// Every input file a job reads (absolute paths as in the job), including the job file itself.
std::vector<std::string> job_input_files(const Job& job);

}  // namespace deform
