// `"method": "mls"`: moving least squares similarity (Schaefer et al. 2006) as complex coordinates
// over the control points (thesis Appendix A), the baseline users know; it ignores the cage.
#include <memory>

#include "planar_job/planar_holomorphic_figures.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar/mls.hpp"

namespace deform {
namespace {

class MlsMethod : public PlanarMethod {
 public:
  explicit MlsMethod(PlanarMethodFields& f) : file_(f.job->file), keys_(read_control_keys(f)) {
    alpha_ = f.top.get_number("alpha", 1.0);
    if (alpha_ <= 0) f.top.get("alpha").fail("expected alpha > 0");
    // MLS fits a similarity (2 complex unknowns): refused here with the field named, not deep in mls.cpp.
    bool distinct = false;
    for (Eigen::Index i = 1; i < keys_.controls.size() && !distinct; ++i) distinct = keys_.controls[i] != keys_.controls[0];
    if (!distinct) f.top.get("controls").fail("MLS needs at least 2 distinct control points");
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    check_controls_inside(keys_, cage, file_);
  }
  double coordinate_columns() const override { return double(keys_.controls.size()); }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("mls"));
    key.add(alpha_);
    key.add(keys_.controls.data(), sizeof(std::complex<double>) * keys_.controls.size());
  }

  void precompute(const Eigen::VectorXcd&, Blob& cached) const override {
    cached.put("Kc", Eigen::MatrixXcd(mls_coordinates(keys_.controls, keys_.controls, alpha_)));
  }
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    return mls_coordinates(keys_.controls, points, alpha_);
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    (void)points;
    if (k_columns != static_cast<int64_t>(keys_.controls.size())) return "K has " + std::to_string(k_columns) + " columns for " + std::to_string(static_cast<int64_t>(keys_.controls.size())) + " control points";
    return cached.mismatch<Eigen::MatrixXcd>("Kc", static_cast<int64_t>(keys_.controls.size()), static_cast<int64_t>(keys_.controls.size()));
  }
  void load(const Blob& cached, nlohmann::json&) override { Kc_ = cached.get_cd("Kc"); }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    add_control_error(Kc_, target, target, quality);  // how closely the controls meet their targets
    return target;
  }

  int function_count() const override { return static_cast<int>(keys_.controls.size()); }
  std::string function_noun() const override { return "control points"; }
  // MLS is no Cauchy-type coordinate: evaluated at the grid points inside the cage.
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    return field_on_grid(cage_, origin, step, w, h, [&](const Eigen::VectorXcd& pts) {
      return Eigen::VectorXcd(mls_coordinates(keys_.controls, pts, alpha_).col(j));
    });
  }

 private:
  std::string file_;
  ControlKeys keys_;
  double alpha_ = 1.0;
  Cage cage_;
  Eigen::MatrixXcd Kc_;
};

}  // namespace

std::unique_ptr<PlanarMethod> make_mls_method(PlanarMethodFields& fields) {
  return std::make_unique<MlsMethod>(fields);
}

}  // namespace deform
