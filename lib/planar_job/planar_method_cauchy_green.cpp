// `"method": "cauchy-green"` (thesis eq. 3.8): the target cage itself is the coefficient vector.
#include <memory>

#include "planar_job/planar_holomorphic_figures.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/quality.hpp"

namespace deform {
namespace {

class CauchyGreenMethod : public PlanarMethod {
 public:
  explicit CauchyGreenMethod(PlanarMethodFields& f) : file_(f.job->file), keys_(read_cage_keys(f)) {}

  void bind(const Cage& cage) override {
    cage_ = cage;
    bind_cage_keys(keys_, cage, file_);
  }
  double coordinate_columns() const override { return double(cage_.z.size()); }
  void hash(ContentHash& key) const override { key.add(std::string_view("cauchy-green")); }

  void precompute(const Eigen::VectorXcd& points, Blob& cached) const override {
    cached.put("D1", derivative_sample(cage_, points));
  }
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override { return cauchy_green(cage_, points); }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    if (k_columns != static_cast<int64_t>(cage_.z.size())) return "K has " + std::to_string(k_columns) + " columns for " + std::to_string(static_cast<int64_t>(cage_.z.size())) + " cage vertices";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("D1", -1, static_cast<int64_t>(cage_.z.size())); !m.empty()) return m;
    if (cached.rows("D1") > points) return "entry 'D1' has more rows than there are points";
    return "";
  }
  void load(const Blob& cached, nlohmann::json&) override {
    D1_ = cached.get_cd("D1");
    fit_ = make_boundary_fit(cage_);
  }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    // Distance of the mapped boundary to the target cage (Szegő's eq. 3.10 measure), exact |g'|.
    const FitError fe = fit_error(fit_, target, target);
    quality["fit_mean"] = fe.mean;
    quality["fit_rms"] = fe.rms;
    quality["fit_max"] = fe.max;
    add_derivative_range(D1_, target, quality);
    return target;
  }

  int function_count() const override { return static_cast<int>(cage_.z.size()); }
  std::string function_noun() const override { return "cage vertices"; }
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    return deform::coordinate_field(cage_, Eigen::MatrixXcd(), j, origin, step, w, h);
  }
  // g = sum_j C_j f_j with f the target cage: g' = sum_j C_j' f_j (first-derivative coordinates, Appendix C)
  bool offers_derivative() const override { return true; }
  Eigen::VectorXcd derivative(const Eigen::VectorXcd& points, int frame) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    return cauchy_green_d1(cage_, points) * target;
  }

 private:
  std::string file_;
  CageKeys keys_;
  Cage cage_;
  Eigen::MatrixXcd D1_;
  BoundaryFit fit_;
};

}  // namespace

std::unique_ptr<PlanarMethod> make_cauchy_green_method(PlanarMethodFields& fields) {
  return std::make_unique<CauchyGreenMethod>(fields);
}

}  // namespace deform
