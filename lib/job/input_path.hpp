#pragma once
// Path fields of a job file: resolved against the job's folder, inputs checked to exist. The job
// parsers and the method units that read their own path fields (a context method's examples) use them.
#include <string>

#include "job/json_reader.hpp"

namespace deform {

struct Job;

/// Resolve an input path field against the job folder (`job.dir`) and check that the file exists; a
/// missing file's message names `job.inputs_from`, the command that makes it, when the job gives one.
/// @param v    the field (a string)
/// @param job  the job being read (its folder, its inputs_from)
/// @return     the absolute, normalised path
/// @throws JobError at the field for an empty name or a missing file
std::string input_path(const JsonValue& v, const Job& job);

/// Resolve an output path field against the job folder (the file need not exist).
/// @throws JobError at the field for an empty name
std::string output_path(const JsonValue& v, const std::string& dir);

}  // namespace deform
