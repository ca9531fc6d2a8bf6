#pragma once
// Shared pieces of job parsing, used by the per-kind parsers.
#include <string>

#include "job/json_reader.hpp"

namespace deform {

/// Resolve a path field against the job folder and check that the file exists.
std::string input_path(const JsonValue& v, const std::string& dir);
/// Resolve an output path field against the job folder (the file need not exist).
std::string output_path(const JsonValue& v, const std::string& dir);

struct Job;
class JsonObject;
void parse_skeletal(const JsonObject& top, Job& job);
void parse_planar(const JsonObject& top, Job& job);

}  // namespace deform
