#pragma once
// The fields of a job left to its method: the job object with the fields its kind's parser read
// already taken, so that the method's unit reads its own and JsonObject::finish() refuses the rest.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "job/json_reader.hpp"

namespace deform {

/// @param json    the whole job object (PlanarJob::json, SkeletalJob::json)
/// @param file    the job file, for messages
/// @param common  the fields the job parser has read (PlanarJob::common_fields, ...)
/// @param caller  the function asking, for the message of a job that was not parsed
/// @throws InternalError if `json` is null (the job did not come from parse_job)
JsonObject method_fields(const std::shared_ptr<const nlohmann::json>& json, const std::string& file,
                         const std::vector<std::string>& common, const char* caller);

}  // namespace deform
