// `"method": "riemann"` (thesis 4.10, eq. 4.9): the Riemann map of the cage interior onto the unit
// disk, f(centre) = 0 and f'(centre) > 0. The map is fixed (keys hold only their frame); the shape is
// drawn onto the disk of the cage's own area centred at the centre point, w = centre + R f(z), so an
// image output shows the image warped onto that disk (the OBJ holds the same points: f = (w - centre) / R).
#include <cmath>
#include <memory>
#include <sstream>

#include "conformal/riemann_map.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "planar_job/planar_conformal_options.hpp"
#include "planar_job/planar_method.hpp"

namespace deform {
namespace {

class RiemannMethod : public PlanarMethod {
 public:
  explicit RiemannMethod(PlanarMethodFields& f) : file_(f.job->file), opt_(read_refine_options(f)) {
    const auto xy = f.top.get("centre").as_numbers(2);
    centre_ = {xy[0], xy[1]};
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    if (!strictly_inside(cage, centre_)) {
      std::ostringstream m;
      m << "(" << centre_.real() << ", " << centre_.imag()
        << ") is not inside the cage: the Riemann map sends its centre to 0 and needs it strictly inside";
      throw JobError(file_, "/centre", m.str());
    }
    radius_ = std::sqrt(std::abs(signed_area(cage.z)) / kPi);
    // two fits (riemann_map.hpp): u = -log|w - z0| without singular vertices, then arg f' with every
    // cage vertex singular, solved while the first is held
    Eigen::VectorXi every(cage.z.size());
    for (Eigen::Index v = 0; v < every.size(); ++v) every[v] = static_cast<int>(v);
    modulus_size_ = checked_refinement(file_, cage, Eigen::VectorXi(), opt_);
    argument_size_ = checked_refinement(file_, cage, every, opt_);
    check_centre_resolved(cage);
  }
  double precompute_bytes() const override {
    return boundary_system_bytes(argument_size_) + 2.0 * 16.0 * modulus_size_.k * double(modulus_size_.s);
  }
  double coordinate_columns() const override { return max_functions(opt_, static_cast<int>(cage_.z.size()), 0); }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("riemann"));
    key.add(centre_.real());
    key.add(centre_.imag());
    hash_refine_options(opt_, key);
  }

  void precompute(const Eigen::VectorXcd&, Blob& cached) const override {
    const RiemannSolution sol = solve_riemann(cage_, centre_, opt_);
    // How far the integral of f' along the boundary lands from the unit circle (the boundary's
    // images are placed on it: riemann_map.hpp)
    Eigen::MatrixXd off(1, 1);
    off(0, 0) = sol.boundary_modulus_error;
    cached.put("boundary_modulus_error", off);
    put_report(cached, "refinement", sol.report);
    put_report(cached, "derivative_refinement", sol.derivative_report);
    put_refined_cage(cached, "riemann.refined.", sol.refined);
    cached.put("riemann.coefficients", Eigen::MatrixXcd(sol.coefficients));
    Eigen::MatrixXcd anchors(sol.anchor_points.size(), 2);
    anchors << sol.anchor_points, sol.anchor_values;
    cached.put("riemann.anchors", anchors);
    cached.put("riemann.anchor_angles", Eigen::MatrixXd(sol.anchor_angles));
    Eigen::MatrixXcd mobius(1, 2);
    mobius << sol.mobius_centre, sol.mobius_rotation;
    cached.put("riemann.mobius", mobius);
    // eq. 4.9 direct, blended in where the map does not crowd (riemann_map.hpp)
    put_refined_cage(cached, "riemann.direct.refined.", sol.direct_refined);
    cached.put("riemann.direct.coefficients", Eigen::MatrixXcd(sol.direct_coefficients));
    Eigen::MatrixXd eps(1, 1);
    eps(0, 0) = sol.direct_error;
    cached.put("riemann.direct.error", eps);
  }
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    Eigen::MatrixXcd K(points.size(), 2);  // w = R f + centre: two columns, two coefficients
    K.col(0) = riemann_points(sol_, points);
    K.col(1).setOnes();
    return K;
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    (void)points;
    // w = R f + centre: K has exactly the two columns of the coefficients (radius, centre).
    if (k_columns != 2) return "K has " + std::to_string(k_columns) + " columns, the Riemann map's have 2";
    if (std::string m = refined_cage_mismatch(cached, "riemann.refined.", static_cast<int>(cage_.z.size())); !m.empty()) return m;
    if (std::string m = report_mismatch(cached, "refinement"); !m.empty()) return m;
    if (std::string m = report_mismatch(cached, "derivative_refinement"); !m.empty()) return m;
    const int64_t r = cached.rows("riemann.refined.z");
    const int64_t s = 2 * r + cached.rows("riemann.refined.singular");
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("riemann.coefficients", s, 1); !m.empty()) return m;
    // r (samples + 1) anchors: every refined vertex and the samples of its piece
    const int64_t a = cached.rows("riemann.anchors");
    if (r < 1 || a < 2 * r || a % r != 0) return "entry 'riemann.anchors' has " + std::to_string(a) + " rows for " + std::to_string(r) + " pieces";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("riemann.anchors", a, 2); !m.empty()) return m;
    if (std::string m = cached.mismatch<Eigen::MatrixXd>("riemann.anchor_angles", a, 1); !m.empty()) return m;
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("riemann.mobius", 1, 2); !m.empty()) return m;
    if (std::string m = refined_cage_mismatch(cached, "riemann.direct.refined.", static_cast<int>(cage_.z.size())); !m.empty()) return m;
    const int64_t rd = cached.rows("riemann.direct.refined.z");
    const int64_t sd = 2 * rd + cached.rows("riemann.direct.refined.singular");
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("riemann.direct.coefficients", sd, 1); !m.empty()) return m;
    if (std::string m = cached.mismatch<Eigen::MatrixXd>("riemann.direct.error", 1, 1); !m.empty()) return m;
    return cached.mismatch<Eigen::MatrixXd>("boundary_modulus_error", 1, 1);
  }
  void load(const Blob& cached, nlohmann::json& summary) override {
    summary["refinement"] = get_report(cached, "refinement");
    summary["derivative_refinement"] = get_report(cached, "derivative_refinement");
    summary["boundary_modulus_error"] = cached.get_d("boundary_modulus_error")(0, 0);
    sol_.cage = cage_;
    sol_.refined = get_refined_cage(cached, "riemann.refined.");
    sol_.centre = centre_;
    sol_.coefficients = cached.get_cd("riemann.coefficients").col(0);
    const Eigen::MatrixXcd anchors = cached.get_cd("riemann.anchors");
    sol_.anchor_points = anchors.col(0);
    sol_.anchor_values = anchors.col(1);
    sol_.anchor_angles = cached.get_d("riemann.anchor_angles").col(0);
    const Eigen::MatrixXcd mobius = cached.get_cd("riemann.mobius");
    sol_.mobius_centre = mobius(0, 0);
    sol_.mobius_rotation = mobius(0, 1);
    sol_.direct_refined = get_refined_cage(cached, "riemann.direct.refined.");
    sol_.direct_coefficients = cached.get_cd("riemann.direct.coefficients").col(0);
    sol_.direct_error = cached.get_d("riemann.direct.error")(0, 0);
    sol_.boundary_modulus_error = cached.get_d("boundary_modulus_error")(0, 0);
    summary["disk"] = {{"centre", {centre_.real(), centre_.imag()}}, {"radius", radius_}};
  }

  Eigen::VectorXcd coefficients(int, nlohmann::json&) const override {
    Eigen::VectorXcd c(2);
    c << radius_, centre_;
    return c;
  }

  int function_count() const override { return 1; }
  std::string function_noun() const override { return "map (function 0 is the Riemann map itself)"; }
  CoordinateField coordinate_field(int, std::complex<double> origin, double step, int w, int h) const override {
    return field_on_grid(cage_, origin, step, w, h, [&](const Eigen::VectorXcd& pts) {
      return riemann_points(solve_riemann(cage_, centre_, opt_), pts);
    });
  }

 private:
  // The first fit's data u = -log|w - centre| peaks within the centre's distance d of the boundary
  // point nearest to it; pieces longer than d cannot follow it, and the map folds (a square of side
  // 100 with its centre 1e-6 .. 1e-2 px from an edge: 37-40 folded triangles; 5 px: none). So a
  // centre closer to the boundary than the mean piece of the finest refinement the job may solve is
  // refused; between that and a safe distance, the frame's fold warning speaks.
  void check_centre_resolved(const Cage& cage) const {
    double perimeter = 0;
    for (Eigen::Index j = 0; j < cage.z.size(); ++j) perimeter += std::abs(cage.z[(j + 1) % cage.z.size()] - cage.z[j]);
    const double piece = perimeter * double(opt_.samples) / modulus_size_.k;
    const double d = boundary_distance(cage, centre_);
    if (d >= piece) return;
    std::ostringstream m;
    m.precision(6);
    m << "(" << centre_.real() << ", " << centre_.imag() << ") lies " << d
      << " px from the boundary, closer than the finest refinement's pieces (" << piece
      << " px on average) can resolve: the map would fold there; move the centre inward or refine further (/refine)";
    throw JobError(file_, "/centre", m.str());
  }

  std::string file_;
  RefineOptions opt_;
  std::complex<double> centre_;
  Cage cage_;
  RefinementSize modulus_size_, argument_size_;  ///< the largest refinements of the two fits
  double radius_ = 1;
  RiemannSolution sol_;  // from load()
};

}  // namespace

std::unique_ptr<PlanarMethod> make_riemann_method(PlanarMethodFields& fields) {
  return std::make_unique<RiemannMethod>(fields);
}

}  // namespace deform
