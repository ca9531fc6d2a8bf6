#pragma once
// The job tests' view of a refused job: parse it and return the message.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.hpp"
#include "job/job.hpp"

namespace deform_test {

/// The message of parsing `j` as job.json in folder `base` (its exit code checked: a bad job, 2);
/// empty if it parsed.
inline std::string parse_error_of(const nlohmann::json& j, const std::string& base) {
  try {
    deform::parse_job(j.dump(), "job.json", base);
  } catch (const deform::JobError& e) {
    CHECK(e.exit_code() == deform::kExitBadJob);
    return e.what();
  }
  return "";
}

/// Whether `part` occurs in `s`.
inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace deform_test
