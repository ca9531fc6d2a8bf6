// Path fields of a job file, resolved against the job's folder.
#include "job/input_path.hpp"

#include <filesystem>

#include "job/job.hpp"

namespace fs = std::filesystem;

namespace deform {

std::string input_path(const JsonValue& v, const Job& job) {
  const std::string s = v.as_string();
  if (s.empty()) v.fail("expected a file name, found an empty string");
  const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : fs::path(job.dir) / s;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    v.fail("file not found: " + p.lexically_normal().string() +
           (job.inputs_from.empty() ? "" : " (this job's generated inputs are made by: " + job.inputs_from + ")"));
  return p.lexically_normal().string();
}

std::string output_path(const JsonValue& v, const std::string& dir) {
  const std::string s = v.as_string();
  if (s.empty()) v.fail("expected a file name, found an empty string");
  const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : fs::path(dir) / s;
  return p.lexically_normal().string();
}

}  // namespace deform
