// `"method": "p2p"` (thesis 3.3.2): p control points, c = N q. N is folded into the coordinates
// (K = C N, p columns), so a frame is one product with the p targets alone. With m derivative
// handles (p2p_derivative_handles.hpp) N has p + m columns and a frame's vector is [q; d].
#include <memory>

#include "core/error.hpp"
#include "core/row_blocked_product.hpp"
#include "planar_job/planar_holomorphic_figures.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar_job/p2p_derivative_handles.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/p2p.hpp"

namespace deform {
namespace {

class P2PMethod : public PlanarMethod {
 public:
  explicit P2PMethod(PlanarMethodFields& f) : file_(f.job->file), keys_(read_control_keys(f)) {
    lambda_ = f.top.get_number("lambda", 1e-3);
    if (lambda_ < 0) f.top.get("lambda").fail("expected lambda >= 0");
    // the boundary samples of the smoothness integral: 16 per edge unless the job says
    if (auto po = f.top.find("p2p")) {
      JsonObject o(*po);
      per_edge_ = o.get_int("samples_per_edge", 16);
      if (per_edge_ < 1 || per_edge_ > 1024)
        o.get("samples_per_edge").fail("expected an integer in 1..1024 (mean boundary samples per edge)");
      o.finish();
    }
    handles_ = read_p2p_derivative_handles(f, static_cast<int>(keys_.controls.size()));
    handle_points_.resize(static_cast<Eigen::Index>(handles_.controls.size()));
    for (size_t j = 0; j < handles_.controls.size(); ++j)
      handle_points_[static_cast<Eigen::Index>(j)] = keys_.controls[handles_.controls[j]];
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    check_controls_inside(keys_, cage, file_);
    // g' of the Cauchy-Green coordinates has no limit at a cage vertex and only one-sided ones on an
    // edge: a derivative handle belongs strictly inside
    for (size_t j = 0; j < handles_.controls.size(); ++j)
      if (!strictly_inside(cage, handle_points_[static_cast<Eigen::Index>(j)]))
        throw JobError(file_, "/derivatives/controls/" + std::to_string(j),
                       "control " + std::to_string(handles_.controls[j]) +
                           " lies on the cage: a derivative handle needs a control strictly inside it");
  }
  double coordinate_columns() const override { return double(columns()); }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("p2p"));
    key.add(lambda_);
    key.add(keys_.controls.data(), sizeof(std::complex<double>) * keys_.controls.size());
    // new fields only when given, so that a job without them keeps its cache key
    if (per_edge_ != 16) key.add(std::string_view("samples_per_edge")).add(static_cast<int64_t>(per_edge_));
    hash_p2p_derivative_handles(handles_, key);
  }

  void precompute(const Eigen::VectorXcd& points, Blob& cached) const override {
    cached.put("D1", derivative_sample(cage_, points));
    cached.put("P", matrix());
    cached.put("Kc", Eigen::MatrixXcd(cauchy_green(cage_, keys_.controls)));
    if (handle_points_.size() > 0) cached.put("Kd", Eigen::MatrixXcd(cauchy_green_d1(cage_, handle_points_)));
  }
  // P folded in (K = C P), so that a frame is one product with the control targets.
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    return row_blocked_product(cauchy_green(cage_, points), P_);
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    if (k_columns != columns()) return "K has " + std::to_string(k_columns) + " columns for " + std::to_string(columns()) + " control points and derivative handles";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("D1", -1, static_cast<int64_t>(cage_.z.size())); !m.empty()) return m;
    if (cached.rows("D1") > points) return "entry 'D1' has more rows than there are points";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("P", static_cast<int64_t>(cage_.z.size()), columns()); !m.empty()) return m;
    if (handle_points_.size() > 0)
      if (std::string m = cached.mismatch<Eigen::MatrixXcd>("Kd", handle_points_.size(), static_cast<int64_t>(cage_.z.size())); !m.empty()) return m;
    return cached.mismatch<Eigen::MatrixXcd>("Kc", static_cast<int64_t>(keys_.controls.size()), static_cast<int64_t>(cage_.z.size()));
  }
  void load(const Blob& cached, nlohmann::json&) override {
    D1_ = cached.get_cd("D1");
    P_ = cached.get_cd("P");
    Kc_ = cached.get_cd("Kc");
    if (handle_points_.size() > 0) Kd_ = cached.get_cd("Kd");
  }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXcd qd = frame_vector(frame);
    const Eigen::VectorXcd c = P_ * qd;  // Cauchy-Green coefficients of the frame
    const Eigen::VectorXcd target = qd.head(static_cast<Eigen::Index>(keys_.controls.size()));
    add_control_error(Kc_, c, target, quality);
    add_derivative_range(D1_, c, quality);
    if (handle_points_.size() == 0) return qd;
    // |g'(h_j) - d_j| / |d_j|: how far the soft derivative rows are met
    quality["derivative_error_max"] = ((Kd_ * c - qd.tail(handle_points_.size())).array().abs() /
                                       qd.tail(handle_points_.size()).array().abs()).maxCoeff();
    return qd;
  }

  int function_count() const override { return static_cast<int>(columns()); }
  std::string function_noun() const override { return "control points"; }
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    return deform::coordinate_field(cage_, matrix(), j, origin, step, w, h);
  }
  // g = C (P [q; d]), a Cauchy-Green map of the least-squares coefficients (3.3.2): g' = C' (P [q; d])
  // (first-derivative coordinates, Appendix C), the derivative the |g'| figures sample
  bool offers_derivative() const override { return true; }
  Eigen::VectorXcd derivative(const Eigen::VectorXcd& points, int frame) const override {
    return cauchy_green_d1(cage_, points) * (P_ * frame_vector(frame));
  }

 private:
  /// The frame's vector [q; d]: the p control targets, then the m handles' derivatives.
  Eigen::VectorXcd frame_vector(int frame) const {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    if (handle_points_.size() == 0) return target;
    Eigen::VectorXcd qd(columns());
    qd << target, p2p_derivatives_at(handles_, keys_.times, frame);
    return qd;
  }
  int64_t columns() const { return static_cast<int64_t>(keys_.controls.size() + handles_.controls.size()); }
  Eigen::MatrixXcd matrix() const {
    if (handle_points_.size() == 0 && per_edge_ == 16) return p2p_matrix(cage_, keys_.controls, lambda_);
    return p2p_matrix(cage_, keys_.controls, handle_points_, handles_.weight, lambda_, per_edge_);
  }

  std::string file_;
  ControlKeys keys_;
  double lambda_ = 1e-3;
  int per_edge_ = 16;
  P2PDerivativeHandles handles_;
  Eigen::VectorXcd handle_points_;  ///< m controls that carry a derivative handle
  Cage cage_;
  Eigen::MatrixXcd D1_, P_, Kc_, Kd_;
};

}  // namespace

std::unique_ptr<PlanarMethod> make_p2p_method(PlanarMethodFields& fields) {
  return std::make_unique<P2PMethod>(fields);
}

}  // namespace deform
