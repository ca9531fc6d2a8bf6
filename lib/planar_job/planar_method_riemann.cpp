// `"method": "riemann"` (thesis 4.10, eq. 4.9): the Riemann map of the cage interior onto the unit
// disk, f(centre) = 0 and f'(centre) > 0. The map is fixed (keys hold only their frame); the shape is
// drawn onto the disk of the cage's own area centred at the centre point, w = centre + R f(z), so an
// image output shows the image warped onto that disk (the OBJ holds the same points: f = (w - centre) / R).
// Optional (issue 19; off by default, each in the unit's key share when given):
//  - "normalise": {"boundary_point": [x, y]}: the disk turned so that this point of the cage's
//    boundary maps to centre + R (normalise_riemann);
//  - "target_shape": {"points", "centre", "boundary_point"}: the shape onto shape B, through the
//    disk, w = B^-1(f(z)) (B's Riemann map with its own centre and normalisation, inverted by
//    riemann_inverse); the output lands on B in its own coordinates;
//  - "inverse": true: the job's cage is the disk itself (its vertices on one circle about "centre"),
//    mapped back onto "target_shape" (w = B^-1((z - centre) / R)): the disk-to-shape warp;
//  - "riemann_formula": "blend" (default) | "direct-eq4.9" | "log-derivative" (RiemannFormula).
#include <cmath>
#include <algorithm>
#include <memory>
#include <optional>
#include <sstream>

#include "conformal/riemann_inverse.hpp"
#include "conformal/riemann_map_derivative.hpp"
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
    read_variants(f);
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    if (target_) bind_target();
    if (inverse_) {
      bind_disk(cage);
      return;
    }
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
    if (boundary_point_) *boundary_point_ = on_boundary(cage, *boundary_point_, "/normalise/boundary_point");
  }
  double precompute_bytes() const override {
    double b = inverse_ ? 0.0 : boundary_system_bytes(argument_size_) + 2.0 * 16.0 * modulus_size_.k * double(modulus_size_.s);
    if (target_) b = std::max(b, boundary_system_bytes(target_->argument_size) + 2.0 * 16.0 * target_->modulus_size.k * double(target_->modulus_size.s));
    return b;
  }
  double coordinate_columns() const override { return max_functions(opt_, static_cast<int>(cage_.z.size()), 0); }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("riemann"));
    key.add(centre_.real());
    key.add(centre_.imag());
    hash_refine_options(opt_, key);
    // issue 19's fields, only when given: an existing job's key is unchanged
    if (formula_ != RiemannFormula::blend) {
      key.add(std::string_view("riemann_formula"));
      key.add(static_cast<int64_t>(formula_));
    }
    if (boundary_point_) {
      key.add(std::string_view("normalise"));
      key.add(boundary_point_->real());
      key.add(boundary_point_->imag());
    }
    if (inverse_) key.add(std::string_view("inverse"));
    if (target_) {
      key.add(std::string_view("target_shape"));
      key.add(target_->cage.z.data(), sizeof(std::complex<double>) * static_cast<size_t>(target_->cage.z.size()));
      key.add(target_->centre.real());
      key.add(target_->centre.imag());
      key.add(static_cast<int64_t>(target_->boundary_point.has_value()));
      if (target_->boundary_point) {
        key.add(target_->boundary_point->real());
        key.add(target_->boundary_point->imag());
      }
    }
  }

  void precompute(const Eigen::VectorXcd&, Blob& cached) const override {
    if (target_) put_solution(cached, "target.", solve_riemann(target_->cage, target_->centre, opt_));
    if (inverse_) return;  // the disk itself: no map of the cage
    put_solution(cached, "", solve_riemann(cage_, centre_, opt_));
  }

  /// The solution's entries, prefixed (the job's own map: no prefix, the names it always had).
  static void put_solution(Blob& cached, const std::string& p, const RiemannSolution& sol) {
    // How far the integral of f' along the boundary lands from the unit circle (the boundary's
    // images are placed on it: riemann_map.hpp)
    Eigen::MatrixXd off(1, 1);
    off(0, 0) = sol.boundary_modulus_error;
    cached.put(p + "boundary_modulus_error", off);
    put_report(cached, p + "refinement", sol.report);
    put_report(cached, p + "derivative_refinement", sol.derivative_report);
    put_refined_cage(cached, p + "riemann.refined.", sol.refined);
    cached.put(p + "riemann.coefficients", Eigen::MatrixXcd(sol.coefficients));
    Eigen::MatrixXcd anchors(sol.anchor_points.size(), 2);
    anchors << sol.anchor_points, sol.anchor_values;
    cached.put(p + "riemann.anchors", anchors);
    cached.put(p + "riemann.anchor_angles", Eigen::MatrixXd(sol.anchor_angles));
    Eigen::MatrixXcd mobius(1, 2);
    mobius << sol.mobius_centre, sol.mobius_rotation;
    cached.put(p + "riemann.mobius", mobius);
    // eq. 4.9 direct, blended in where the map does not crowd (riemann_map.hpp)
    put_refined_cage(cached, p + "riemann.direct.refined.", sol.direct_refined);
    cached.put(p + "riemann.direct.coefficients", Eigen::MatrixXcd(sol.direct_coefficients));
    Eigen::MatrixXd eps(1, 1);
    eps(0, 0) = sol.direct_error;
    cached.put(p + "riemann.direct.error", eps);
  }
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    Eigen::MatrixXcd K(points.size(), 2);  // w = R f + centre: two columns, two coefficients
    if (!target_) {
      K.col(0) = riemann_points(sol_, points);
    } else {
      // the shape (or the disk) onto the disk, then B's inverse: K c = K.col(0), c = (1, 0)
      Eigen::VectorXcd w = inverse_ ? Eigen::VectorXcd((points.array() - centre_) / radius_) : riemann_points(sol_, points);
      // A's map may land past the circle by its boundary error (an inside point 1e-4 px from the
      // horse's boundary, boundary_modulus_error 1e-3): such a point is on the circle to that accuracy
      for (Eigen::Index i = 0; i < w.size(); ++i)
        if (std::abs(w[i]) > 1) w[i] /= std::abs(w[i]);
      K.col(0) = riemann_inverse(target_->sol, target_->table, w);
    }
    K.col(1).setOnes();
    return K;
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    (void)points;
    // w = R f + centre: K has exactly the two columns of the coefficients (radius, centre).
    if (k_columns != 2) return "K has " + std::to_string(k_columns) + " columns, the Riemann map's have 2";
    if (target_) {
      if (std::string m = solution_mismatch(cached, "target.", static_cast<int>(target_->cage.z.size())); !m.empty()) return m;
    }
    return inverse_ ? "" : solution_mismatch(cached, "", static_cast<int>(cage_.z.size()));
  }
  static std::string solution_mismatch(const Blob& cached, const std::string& p, int n) {
    if (std::string m = refined_cage_mismatch(cached, p + "riemann.refined.", n); !m.empty()) return m;
    if (std::string m = report_mismatch(cached, p + "refinement"); !m.empty()) return m;
    if (std::string m = report_mismatch(cached, p + "derivative_refinement"); !m.empty()) return m;
    const int64_t r = cached.rows(p + "riemann.refined.z");
    const int64_t s = 2 * r + cached.rows(p + "riemann.refined.singular");
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>(p + "riemann.coefficients", s, 1); !m.empty()) return m;
    // r (samples + 1) anchors: every refined vertex and the samples of its piece
    const int64_t a = cached.rows(p + "riemann.anchors");
    if (r < 1 || a < 2 * r || a % r != 0) return "entry '" + p + "riemann.anchors' has " + std::to_string(a) + " rows for " + std::to_string(r) + " pieces";
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>(p + "riemann.anchors", a, 2); !m.empty()) return m;
    if (std::string m = cached.mismatch<Eigen::MatrixXd>(p + "riemann.anchor_angles", a, 1); !m.empty()) return m;
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>(p + "riemann.mobius", 1, 2); !m.empty()) return m;
    if (std::string m = refined_cage_mismatch(cached, p + "riemann.direct.refined.", n); !m.empty()) return m;
    const int64_t rd = cached.rows(p + "riemann.direct.refined.z");
    const int64_t sd = 2 * rd + cached.rows(p + "riemann.direct.refined.singular");
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>(p + "riemann.direct.coefficients", sd, 1); !m.empty()) return m;
    if (std::string m = cached.mismatch<Eigen::MatrixXd>(p + "riemann.direct.error", 1, 1); !m.empty()) return m;
    return cached.mismatch<Eigen::MatrixXd>(p + "boundary_modulus_error", 1, 1);
  }
  void load(const Blob& cached, nlohmann::json& summary) override {
    if (target_) {
      nlohmann::json ts;
      target_->sol = get_solution(cached, "target.", target_->cage, target_->centre, ts);
      target_->sol.formula = formula_;
      if (target_->boundary_point) normalise_riemann(target_->sol, *target_->boundary_point);
      // the inverse's starting table: about 20 triangle edges across B (Newton converges from its
      // interpolation in a few steps; the table's forward evaluations are the larger cost)
      target_->table = riemann_inverse_table(target_->sol, cage_scale(target_->cage) / 20);
      summary["target_shape"] = ts;
    }
    if (inverse_) {
      summary["disk"] = {{"centre", {centre_.real(), centre_.imag()}}, {"radius", radius_}};
      return;
    }
    sol_ = get_solution(cached, "", cage_, centre_, summary);
    sol_.formula = formula_;
    if (boundary_point_) normalise_riemann(sol_, *boundary_point_);
    if (!target_) summary["disk"] = {{"centre", {centre_.real(), centre_.imag()}}, {"radius", radius_}};
  }
  static RiemannSolution get_solution(const Blob& cached, const std::string& p, const Cage& cage, std::complex<double> centre,
                                      nlohmann::json& summary) {
    summary["refinement"] = get_report(cached, p + "refinement");
    summary["derivative_refinement"] = get_report(cached, p + "derivative_refinement");
    summary["boundary_modulus_error"] = cached.get_d(p + "boundary_modulus_error")(0, 0);
    RiemannSolution sol;
    sol.cage = cage;
    sol.refined = get_refined_cage(cached, p + "riemann.refined.");
    sol.centre = centre;
    sol.coefficients = cached.get_cd(p + "riemann.coefficients").col(0);
    const Eigen::MatrixXcd anchors = cached.get_cd(p + "riemann.anchors");
    sol.anchor_points = anchors.col(0);
    sol.anchor_values = anchors.col(1);
    sol.anchor_angles = cached.get_d(p + "riemann.anchor_angles").col(0);
    const Eigen::MatrixXcd mobius = cached.get_cd(p + "riemann.mobius");
    sol.mobius_centre = mobius(0, 0);
    sol.mobius_rotation = mobius(0, 1);
    sol.direct_refined = get_refined_cage(cached, p + "riemann.direct.refined.");
    sol.direct_coefficients = cached.get_cd(p + "riemann.direct.coefficients").col(0);
    sol.direct_error = cached.get_d(p + "riemann.direct.error")(0, 0);
    sol.boundary_modulus_error = cached.get_d(p + "boundary_modulus_error")(0, 0);
    return sol;
  }

  Eigen::VectorXcd coefficients(int, nlohmann::json&) const override {
    Eigen::VectorXcd c(2);
    if (target_) c << 1.0, 0.0;  // K's first column is already on B
    else c << radius_, centre_;
    return c;
  }

  int function_count() const override { return 1; }
  std::string function_noun() const override { return "map (function 0 is the Riemann map itself)"; }
  CoordinateField coordinate_field(int, std::complex<double> origin, double step, int w, int h) const override {
    return field_on_grid(cage_, origin, step, w, h, [&](const Eigen::VectorXcd& pts) {
      if (inverse_) return Eigen::VectorXcd((pts.array() - centre_) / radius_);
      RiemannSolution sol = solve_riemann(cage_, centre_, opt_);
      sol.formula = formula_;
      if (boundary_point_) normalise_riemann(sol, *boundary_point_);
      return riemann_points(sol, pts);
    });
  }
  // The frame's map is holomorphic (the riemann_points blend up to its switch band:
  // riemann_map_derivative) and so is its inverse, so g' follows from f' (riemann_map_derivative) by
  // the chain rule: w = centre + R f(z) gives R f'(z); target_shape's w = B^-1(f(z)) gives
  // f'(z) / B'(w), and inverse's w = B^-1((z - centre) / R) gives 1 / (R B'(w)), with w the frame's
  // own image of z (riemann_inverse: Newton's root of the B riemann_points evaluates, so 1 / B' there
  // is the derivative of the inverse the job writes, to Newton's convergence).
  bool offers_derivative() const override { return true; }
  Eigen::VectorXcd derivative(const Eigen::VectorXcd& points, int) const override {
    if (!target_) return radius_ * riemann_map_derivative(sol_, points);
    const Eigen::VectorXcd w = coordinates(points).col(0);
    const Eigen::VectorXcd db = riemann_map_derivative(target_->sol, w);
    if (inverse_) return (1.0 / (radius_ * db.array())).matrix();
    return (riemann_map_derivative(sol_, points).array() / db.array()).matrix();
  }

 private:
  /// B of "target_shape": its cage, centre and optional normalisation; after load its map and table.
  struct Target {
    Cage cage;
    std::complex<double> centre;
    std::optional<std::complex<double>> boundary_point;
    RefinementSize modulus_size, argument_size;
    RiemannSolution sol;
    RiemannInverseTable table;
  };

  void read_variants(PlanarMethodFields& f) {
    const std::string formula = f.top.get_choice("riemann_formula", {"blend", "direct-eq4.9", "log-derivative"}, "blend");
    formula_ = formula == "direct-eq4.9" ? RiemannFormula::direct
               : formula == "log-derivative" ? RiemannFormula::log_derivative
                                             : RiemannFormula::blend;
    if (auto n = f.top.find("normalise")) {
      JsonObject no(*n);
      const auto b = no.get("boundary_point").as_numbers(2);
      boundary_point_ = std::complex<double>(b[0], b[1]);
      no.finish();
    }
    if (auto t = f.top.find("target_shape")) {
      JsonObject to(*t);
      target_ = std::make_shared<Target>();
      const Eigen::VectorXcd pts = read_points(to.get("points"), 3);
      target_->cage = make_cage(pts, f.job->file + ": /target_shape/points");
      const auto c = to.get("centre").as_numbers(2);
      target_->centre = {c[0], c[1]};
      if (auto b = to.find("boundary_point")) {
        const auto xy = b->as_numbers(2);
        target_->boundary_point = std::complex<double>(xy[0], xy[1]);
      }
      to.finish();
    }
    inverse_ = f.top.get_bool("inverse", false);
    if (inverse_ && !target_)
      f.top.get("inverse").fail("an inverse Riemann map needs the shape the disk maps back onto: give /target_shape "
                                "{\"points\": [[x, y], ...], \"centre\": [x, y]} (the job's cage is then the disk)");
    if (inverse_ && boundary_point_)
      f.top.get("normalise").fail("with /inverse the job's cage is the disk and has no Riemann map to normalise; "
                                  "give /target_shape/boundary_point instead");
  }

  /// /inverse: the job's cage must be the disk (every vertex at one distance from /centre, to 1e-6).
  void bind_disk(const Cage& cage) {
    double lo = 1e300, hi = 0;
    for (Eigen::Index v = 0; v < cage.z.size(); ++v) {
      lo = std::min(lo, std::abs(cage.z[v] - centre_));
      hi = std::max(hi, std::abs(cage.z[v] - centre_));
    }
    if (!(hi > 0) || hi - lo > 1e-6 * hi) {
      std::ostringstream m;
      m.precision(8);
      m << "the job has no disk: with /inverse the cage must be the disk the warp starts from (its vertices on one "
           "circle about /centre), but their distances from (" << centre_.real() << ", " << centre_.imag() << ") run from "
        << lo << " to " << hi << " px";
      throw JobError(file_, "/inverse", m.str());
    }
    radius_ = hi;  // vertices on the circle |w| = 1, the edges' points (chords) inside it
  }

  void bind_target() {
    Target& t = *target_;
    if (!strictly_inside(t.cage, t.centre)) {
      std::ostringstream m;
      m << "(" << t.centre.real() << ", " << t.centre.imag() << ") is not strictly inside /target_shape/points";
      throw JobError(file_, "/target_shape/centre", m.str());
    }
    Eigen::VectorXi every(t.cage.z.size());
    for (Eigen::Index v = 0; v < every.size(); ++v) every[v] = static_cast<int>(v);
    t.modulus_size = checked_refinement(file_, t.cage, Eigen::VectorXi(), opt_);
    t.argument_size = checked_refinement(file_, t.cage, every, opt_);
    if (t.boundary_point) t.boundary_point = on_boundary(t.cage, *t.boundary_point, "/target_shape/boundary_point");
  }

  /// The point of the cage's boundary nearest b, which must lie within 1e-6 of the cage's scale of it.
  std::complex<double> on_boundary(const Cage& cage, std::complex<double> b, const std::string& field) const {
    const long n = cage.z.size();
    double best = 1e300;
    std::complex<double> at = b;
    for (long j = 0; j < n; ++j) {
      const std::complex<double> a = cage.z[j], e = cage.z[(j + 1) % n] - a;
      const double t = std::clamp(std::real((b - a) / e), 0.0, 1.0);
      const std::complex<double> p = a + t * e;
      if (std::abs(b - p) < best) best = std::abs(b - p), at = p;
    }
    if (!(best <= 1e-6 * cage_scale(cage))) {
      std::ostringstream m;
      m.precision(10);
      m << "(" << b.real() << ", " << b.imag() << ") is " << best
        << " px from the cage's boundary: the point sent to the disk's boundary point 1 must lie on the boundary "
           "(within 1e-6 of the cage's size)";
      throw JobError(file_, field, m.str());
    }
    return at;
  }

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
  RiemannFormula formula_ = RiemannFormula::blend;
  std::optional<std::complex<double>> boundary_point_;
  bool inverse_ = false;
  std::shared_ptr<Target> target_;  ///< set only with target_shape
};

}  // namespace

std::unique_ptr<PlanarMethod> make_riemann_method(PlanarMethodFields& fields) {
  return std::make_unique<RiemannMethod>(fields);
}

}  // namespace deform
