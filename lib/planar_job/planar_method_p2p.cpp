// `"method": "p2p"` (thesis 3.3.2): p control points, c = N q. N is folded into the coordinates
// (K = C N, p columns), so a frame is one product with the p targets alone.
#include <memory>

#include "core/row_blocked_product.hpp"
#include "planar_job/planar_holomorphic_figures.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/p2p.hpp"

namespace deform {
namespace {

class P2PMethod : public PlanarMethod {
 public:
  explicit P2PMethod(PlanarMethodFields& f) : file_(f.job->file), keys_(read_control_keys(f)) {
    lambda_ = f.top.get_number("lambda", 1e-3);
    if (lambda_ < 0) f.top.get("lambda").fail("expected lambda >= 0");
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    check_controls_inside(keys_, cage, file_);
  }
  double coordinate_columns() const override { return double(keys_.controls.size()); }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("p2p"));
    key.add(lambda_);
    key.add(keys_.controls.data(), sizeof(std::complex<double>) * keys_.controls.size());
  }

  void precompute(const Eigen::VectorXcd& points, Blob& cached) const override {
    cached.put("D1", derivative_sample(cage_, points));
    cached.put("P", p2p_matrix(cage_, keys_.controls, lambda_));
    cached.put("Kc", Eigen::MatrixXcd(cauchy_green(cage_, keys_.controls)));
  }
  // P folded in (K = C P), so that a frame is one product with the control targets.
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    return row_blocked_product(cauchy_green(cage_, points), P_);
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    if (k_columns != static_cast<int64_t>(keys_.controls.size())) return "K has " + std::to_string(k_columns) + " columns for " + std::to_string(static_cast<int64_t>(keys_.controls.size())) + " control points";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("D1", -1, static_cast<int64_t>(cage_.z.size())); !m.empty()) return m;
    if (cached.rows("D1") > points) return "entry 'D1' has more rows than there are points";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("P", static_cast<int64_t>(cage_.z.size()), static_cast<int64_t>(keys_.controls.size())); !m.empty()) return m;
    return cached.mismatch<Eigen::MatrixXcd>("Kc", static_cast<int64_t>(keys_.controls.size()), static_cast<int64_t>(cage_.z.size()));
  }
  void load(const Blob& cached, nlohmann::json&) override {
    D1_ = cached.get_cd("D1");
    P_ = cached.get_cd("P");
    Kc_ = cached.get_cd("Kc");
  }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    const Eigen::VectorXcd c = P_ * target;  // Cauchy-Green coefficients of the frame
    add_control_error(Kc_, c, target, quality);
    add_derivative_range(D1_, c, quality);
    return target;
  }

  int function_count() const override { return static_cast<int>(keys_.controls.size()); }
  std::string function_noun() const override { return "control points"; }
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    return deform::coordinate_field(cage_, p2p_matrix(cage_, keys_.controls, lambda_), j, origin, step, w, h);
  }

 private:
  std::string file_;
  ControlKeys keys_;
  double lambda_ = 1e-3;
  Cage cage_;
  Eigen::MatrixXcd D1_, P_, Kc_;
};

}  // namespace

std::unique_ptr<PlanarMethod> make_p2p_method(PlanarMethodFields& fields) {
  return std::make_unique<P2PMethod>(fields);
}

}  // namespace deform
