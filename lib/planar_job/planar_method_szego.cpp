// `"method": "szego"` (thesis 3.3.1): the Cauchy-Green map whose boundary fits the target cage best,
// c = M f. M is folded into the coordinates (K = C M), so a frame is one product with f alone.
#include <memory>

#include "core/row_blocked_product.hpp"
#include "planar_job/planar_holomorphic_figures.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/quality.hpp"
#include "planar/szego.hpp"

namespace deform {
namespace {

class SzegoMethod : public PlanarMethod {
 public:
  explicit SzegoMethod(PlanarMethodFields& f) : file_(f.job->file), keys_(read_cage_keys(f)) {
    if (auto sz = f.top.find("szego")) {
      JsonObject so(*sz);
      samples_ = so.get_int("samples_per_edge", 16);
      if (samples_ < 2 || samples_ > 4096) so.get("samples_per_edge").fail("expected 2..4096");
      so.finish();
    }
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    bind_cage_keys(keys_, cage, file_);
  }
  double coordinate_columns() const override { return double(cage_.z.size()); }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("szego"));
    key.add(static_cast<int64_t>(samples_));
  }

  void precompute(const Eigen::VectorXcd& points, Blob& cached) const override {
    cached.put("D1", derivative_sample(cage_, points));
    cached.put("M", szego_matrix(cage_, samples_));
  }
  // M folded in (K = C M), so that a frame is one product with the target cage.
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    return row_blocked_product(cauchy_green(cage_, points), M_);
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    if (k_columns != static_cast<int64_t>(cage_.z.size())) return "K has " + std::to_string(k_columns) + " columns for " + std::to_string(static_cast<int64_t>(cage_.z.size())) + " cage vertices";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("D1", -1, static_cast<int64_t>(cage_.z.size())); !m.empty()) return m;
    if (cached.rows("D1") > points) return "entry 'D1' has more rows than there are points";
    return cached.mismatch<Eigen::MatrixXcd>("M", static_cast<int64_t>(cage_.z.size()), static_cast<int64_t>(cage_.z.size()));
  }
  void load(const Blob& cached, nlohmann::json&) override {
    D1_ = cached.get_cd("D1");
    M_ = cached.get_cd("M");
    fit_ = make_boundary_fit(cage_);
  }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    const Eigen::VectorXcd c = M_ * target;  // the virtual polygon u = M f (eq. 3.11)
    const FitError fe = fit_error(fit_, target, c);
    quality["fit_mean"] = fe.mean;
    quality["fit_rms"] = fe.rms;
    quality["fit_max"] = fe.max;
    add_derivative_range(D1_, c, quality);
    return target;
  }

  int function_count() const override { return static_cast<int>(cage_.z.size()); }
  std::string function_noun() const override { return "cage vertices"; }
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    return deform::coordinate_field(cage_, szego_matrix(cage_, samples_), j, origin, step, w, h);
  }
  // g = C (M f) with the virtual polygon M f (eq. 3.11): g' = C' (M f)
  bool offers_derivative() const override { return true; }
  Eigen::VectorXcd derivative(const Eigen::VectorXcd& points, int frame) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    return cauchy_green_d1(cage_, points) * (M_ * target);
  }

 private:
  std::string file_;
  CageKeys keys_;
  int samples_ = 16;
  Cage cage_;
  Eigen::MatrixXcd D1_, M_;
  BoundaryFit fit_;
};

}  // namespace

std::unique_ptr<PlanarMethod> make_szego_method(PlanarMethodFields& fields) {
  return std::make_unique<SzegoMethod>(fields);
}

}  // namespace deform
