#include "job/method_fields.hpp"

#include "core/error.hpp"

namespace deform {

JsonObject method_fields(const std::shared_ptr<const nlohmann::json>& json, const std::string& file,
                         const std::vector<std::string>& common, const char* caller) {
  if (!json) throw InternalError(caller, "called on a job that parse_job did not make");
  JsonObject top(JsonValue(*json, file, ""));
  for (const std::string& name : common) top.find(name);  // read by the job parser
  return top;
}

}  // namespace deform
