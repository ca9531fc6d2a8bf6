#pragma once
// The fields every `"kind": "skeletal"` job has (thesis chapter 2): rest mesh, skeleton, handles, poses,
// method name, pin, root, cut-off. The method's own fields are read by its unit (skeletal_job/skeletal_method.hpp).
#include "job/json_reader.hpp"

namespace deform {

struct Job;

/// Read the skeletal job's common fields from `top` into `job` (their names are then `top.taken()`).
/// @throws JobError naming the job file and the JSON path of the bad field
void parse_skeletal(const JsonObject& top, Job& job);

}  // namespace deform
