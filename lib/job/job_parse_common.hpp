#pragma once
// Shared pieces of job parsing, used by the per-kind parsers.
#include <string>

#include "job/json_reader.hpp"

namespace deform {

struct Job;
/// Resolve a path field against the job folder (`job.dir`) and check that the file exists; a missing
/// file's message names `job.inputs_from`, the command that makes it, when the job gives one.
std::string input_path(const JsonValue& v, const Job& job);
/// Resolve an output path field against the job folder (the file need not exist).
std::string output_path(const JsonValue& v, const std::string& dir);

class JsonObject;
void parse_skeletal(const JsonObject& top, Job& job);
void parse_planar(const JsonObject& top, Job& job);

}  // namespace deform
