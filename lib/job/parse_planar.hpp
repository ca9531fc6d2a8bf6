#pragma once
// The fields every `"kind": "planar"` job has (thesis chapters 3 and 4): image, mesh, cage, method name,
// density, precision, supersamples, key frames and their interpolation. The method's own fields and key contents are read by
// its unit (planar_job/planar_method.hpp).
#include "job/json_reader.hpp"

namespace deform {

struct Job;

/// Read the planar job's common fields from `top` into `job` (their names are then `top.taken()`).
/// @throws JobError naming the job file and the JSON path of the bad field
void parse_planar(const JsonObject& top, Job& job);

}  // namespace deform
