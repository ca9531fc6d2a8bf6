// `"method": "mls"`: moving least squares (Schaefer et al. 2006), the baseline users know, in its
// three variants (`"variant"`): similarity (the default, as complex coordinates over the control
// points, thesis Appendix A), affine (real coordinates) and rigid (non-linear in the targets: mapped
// directly). It weighs the control points only: with a cage it maps the cage's triangulation, without
// one the whole image (a regular grid over it, planar_coordinates_stage).
#include <memory>

#include "planar_job/planar_holomorphic_figures.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar/mls.hpp"
#include "planar/mls_variants.hpp"

namespace deform {
namespace {

/// Whether some three of the points span a triangle (twice its area beyond 1e-12 of the points'
/// bounding box squared): the affine variant's 2 x 2 moment matrix is singular otherwise.
bool spans_plane(const Eigen::VectorXcd& p) {
  const double sx = p.real().maxCoeff() - p.real().minCoeff(), sy = p.imag().maxCoeff() - p.imag().minCoeff();
  const double tol = 1e-12 * (sx * sx + sy * sy);
  for (Eigen::Index i = 1; i < p.size(); ++i)
    for (Eigen::Index j = i + 1; j < p.size(); ++j)
      if (std::abs(std::imag(std::conj(p[i] - p[0]) * (p[j] - p[0]))) > tol) return true;
  return false;
}

class MlsMethod : public PlanarMethod {
 public:
  explicit MlsMethod(PlanarMethodFields& f) : file_(f.job->file), keys_(read_control_keys(f)) {
    alpha_ = f.top.get_number("alpha", 1.0);
    if (alpha_ <= 0) f.top.get("alpha").fail("expected alpha > 0");
    if (const auto v = f.top.find("variant")) {
      const std::string name = v->as_string();
      if (!parse_mls_variant(name, variant_)) v->fail("'" + name + "' is not an MLS variant: expected affine, similarity or rigid");
    }
    // A similarity or rigid map has 2 complex unknowns, an affine one 3: refused here with the field
    // named, not deep in mls.cpp.
    bool distinct = false;
    for (Eigen::Index i = 1; i < keys_.controls.size() && !distinct; ++i) distinct = keys_.controls[i] != keys_.controls[0];
    if (!distinct) f.top.get("controls").fail("MLS needs at least 2 distinct control points");
    if (variant_ == MlsVariant::kAffine && !spans_plane(keys_.controls))
      f.top.get("controls").fail("affine MLS needs 3 control points not on one line");
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    check_controls_inside(keys_, cage, file_);
  }
  // MLS weighs the control points only; without a cage the controls may lie anywhere (the image's
  // rectangle bounds the grid, not the fit).
  bool needs_cage() const override { return false; }
  void bind_image_frame(const Cage& frame) override { cage_ = frame; }
  bool maps_directly() const override { return variant_ == MlsVariant::kRigid; }
  Eigen::VectorXcd map_directly(const Eigen::VectorXcd& points, const Eigen::VectorXcd& c) const override {
    return mls_rigid_warp(keys_.controls, c, points, alpha_);
  }

  // rigid keeps no K (maps_directly)
  double coordinate_columns() const override { return double(columns_of_k()); }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("mls"));
    key.add(alpha_);
    key.add(keys_.controls.data(), sizeof(std::complex<double>) * keys_.controls.size());
    // Only a variant other than the default enters: the similarity jobs keep their keys (and entries).
    if (variant_ != MlsVariant::kSimilarity) key.add(std::string_view(mls_variant_name(variant_)));
  }

  void precompute(const Eigen::VectorXcd&, Blob& cached) const override {
    cached.put("Kc", Eigen::MatrixXcd(coordinates(keys_.controls)));
  }
  // Rigid has no coordinates (its map is non-linear in the targets): `deform export coords` shows
  // those of its similarity, the fit whose direction it keeps; its frames use map_directly, no K.
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    if (variant_ == MlsVariant::kAffine) return mls_affine_coordinates(keys_.controls, points, alpha_);
    return mls_coordinates(keys_.controls, points, alpha_);
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    (void)points;
    if (k_columns != columns_of_k()) return "K has " + std::to_string(k_columns) + " columns for " + std::to_string(static_cast<int64_t>(keys_.controls.size())) + " control points";
    return cached.mismatch<Eigen::MatrixXcd>("Kc", static_cast<int64_t>(keys_.controls.size()), static_cast<int64_t>(keys_.controls.size()));
  }
  void load(const Blob& cached, nlohmann::json&) override { Kc_ = cached.get_cd("Kc"); }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    // how closely the controls meet their targets (every variant interpolates them)
    if (variant_ == MlsVariant::kRigid) {
      const Eigen::VectorXcd at = mls_rigid_warp(keys_.controls, target, keys_.controls, alpha_);
      add_control_error(Eigen::MatrixXcd::Identity(at.size(), at.size()), at, target, quality);
    } else {
      add_control_error(Kc_, target, target, quality);
    }
    return target;
  }

  int function_count() const override { return static_cast<int>(keys_.controls.size()); }
  std::string function_noun() const override { return "control points"; }
  // MLS is no Cauchy-type coordinate: evaluated at the grid points inside the cage.
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    return field_on_grid(cage_, origin, step, w, h, [&](const Eigen::VectorXcd& pts) {
      return Eigen::VectorXcd(coordinates(pts).col(j));
    });
  }

 private:
  int64_t columns_of_k() const { return variant_ == MlsVariant::kRigid ? 0 : static_cast<int64_t>(keys_.controls.size()); }

  std::string file_;
  ControlKeys keys_;
  double alpha_ = 1.0;
  MlsVariant variant_ = MlsVariant::kSimilarity;
  Cage cage_;
  Eigen::MatrixXcd Kc_;
};

}  // namespace

std::unique_ptr<PlanarMethod> make_mls_method(PlanarMethodFields& fields) {
  return std::make_unique<MlsMethod>(fields);
}

}  // namespace deform
