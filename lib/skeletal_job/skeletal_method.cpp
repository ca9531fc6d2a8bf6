// What a skeletal method without an anchors stage answers (skeletal_method.hpp).
#include "skeletal_job/skeletal_method.hpp"

#include "core/error.hpp"

namespace deform {

void SkeletalMethod::export_anchors(const SkeletalPrecompute&, StageCache&, const std::string&) const {
  // The driver asks has_anchors_stage() first and refuses the job with its own message.
  throw InternalError("SkeletalMethod::export_anchors", "called on a method without an anchors stage");
}

}  // namespace deform
