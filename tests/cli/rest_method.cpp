// A trivial skeletal method, added from outside the library as any new method is: one unit file (this
// one) and one registry line (test_method_extension.cpp). It returns the rest mesh for every pose
// and reads one field of its own, "offset", added to every position.
#include <memory>

#include "skeletal_job/skeletal_method.hpp"

namespace deform_test {

class RestMethod : public deform::SkeletalMethod {
 public:
  explicit RestMethod(deform::SkeletalMethodFields& f) {
    if (auto o = f.top.find("offset")) offset_ = o->as_number();
  }
  deform::SkeletalSystem system() const override { return deform::SkeletalSystem::kInfluenceFields; }
  void prepare(const deform::SkeletalPrecompute& pre, deform::StageCache&, deform::Stage, nlohmann::json& summary) override {
    rest_ = pre.in.rest.V;
    summary["rest_offset"] = offset_;
  }
  Eigen::MatrixXd solve(const deform::SkeletalFramePose&, nlohmann::json& report) const override {
    report["rest_method"] = true;
    return rest_.array() + offset_;
  }

 private:
  double offset_ = 0;
  Eigen::MatrixXd rest_;
};

std::unique_ptr<deform::SkeletalMethod> make_rest_method(deform::SkeletalMethodFields& fields) {
  return std::make_unique<RestMethod>(fields);
}

}  // namespace deform_test
