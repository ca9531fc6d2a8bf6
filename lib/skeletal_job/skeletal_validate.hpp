#pragma once
// `deform validate` of a skeletal job (a row of the table of job kinds, pipeline/job_kinds.cpp).
#include <nlohmann/json.hpp>

#include "job/job.hpp"

namespace deform {

/// `deform validate` of a skeletal job: the mesh, rig and method checks of the precompute, and the
/// conditioning of the system the method factors.
/// @param warnings  receives warnings (strings)
/// @return          figures (counts, root bone, conditioning, the method's own)
nlohmann::json validate_skeletal(const Job& job, nlohmann::json& warnings);

}  // namespace deform
