// `"method": "conformal"` (thesis chapter 4): a conformal map by angle prescription. Keys prescribe the
// boundary's change of direction theta at the singular vertices, by rotational handles (4.7.1) or by a
// target cage with optional per-edge tension (4.7.2); keys blend theta per frame (linearly by default,
// or step or smooth: the job's "interpolation"), unwrapped (4.3.3), so every frame is conformal
// (f' = exp(g) never vanishes) and a handle turned by 1080 degrees passes through three full turns. The three global degrees of freedom are fixed by an anchor point or
// by a scale and translation fit to the (interpolated) target cage, or to the source cage for handles.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "conformal/angle_prescription.hpp"
#include "conformal/conformal_map.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "planar_job/conformal_cage_winding.hpp"
#include "planar_job/conformal_key_fields.hpp"
#include "planar_job/conformal_keyed_anchor.hpp"
#include "planar_job/planar_conformal_cache.hpp"
#include "planar_job/planar_conformal_derivative.hpp"
#include "planar_job/planar_conformal_options.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar_job/smooth_opening_extremes.hpp"
#include "planar/quality.hpp"

namespace deform {
namespace {

constexpr double kDegree = kPi / 180;

class ConformalMethod : public PlanarMethod {
 public:
  explicit ConformalMethod(PlanarMethodFields& f) : file_(f.job->file), opt_(read_refine_options(f)) {
    times_ = f.times;
    for (const JsonObject& ko : f.keys)  // where a key's mode comes from, for check_smooth_segments
      mode_paths_.push_back(ko.has("interpolation") ? ko.value().path() + "/interpolation" : "/interpolation");
    read_singular(f.top);
    anchor_ = read_conformal_anchor(f);
    // issue 19: the thesis's eq. 4.7 (fit D d to f') for reproduction; off by default
    antiderivative_ = f.top.get_choice("antiderivative", {"boundary-integral", "eq4.7"}, "boundary-integral") == "eq4.7"
                          ? AntiderivativeMethod::derivative_fit
                          : AntiderivativeMethod::boundary_integral;
    require_keys(f, "a list of {\"frame\": F, \"cage\": [[x, y], ...]} or {\"frame\": F, \"handles\": [...]}");
    // All keys of one kind: target cages, or rotational handles.
    by_cage_ = !f.keys.empty() && f.keys.front().has("cage");
    for (size_t k = 0; k < f.keys.size(); ++k) {
      JsonObject& ko = f.keys[k];
      if (by_cage_ != ko.has("cage") || by_cage_ == ko.has("handles"))
        ko.value().fail(by_cage_ ? "expected a target \"cage\" like the first key (keys are all cages or all handles)"
                                 : "expected \"handles\" like the first key (keys are all cages or all handles)");
    }
    if (by_cage_) {
      cage_keys_ = read_cage_keys(f);
      for (JsonObject& ko : f.keys) {
        tension_given_.push_back(read_tensions(ko));
        tension_paths_.push_back(ko.value().path() + "/tension");
        edge_angles_.push_back(read_edge_angles(ko));
      }
    } else {
      if (singular_given_.empty())
        f.top.get("singular").fail("rotational handles need the singular vertices they turn");
      for (JsonObject& ko : f.keys) handle_keys_.push_back(read_handle_key(ko, singular_given_.size()));
    }
  }

  void bind(const Cage& cage) override {
    cage_ = cage;
    const std::set<int> singular_input = bind_singular(cage);
    if (anchor_.point && !strictly_inside(cage, *anchor_.point)) {
      std::ostringstream m;
      m << "(" << anchor_.point->real() << ", " << anchor_.point->imag() << ") is not inside the cage";
      throw JobError(file_, "/anchor/point", m.str());
    }
    theta_.clear();
    if (by_cage_) {
      bind_cage_keys(cage_keys_, cage, file_);
      check_target_orientation();
      for (size_t k = 0; k < cage_keys_.target.size(); ++k) theta_.push_back(cage_key_theta(k));
      grade_changed_corners();
    } else {
      for (const HandleKey& hk : handle_keys_) theta_.push_back(handle_key_theta(hk, singular_input));
    }
    for (size_t k = 0; k < theta_.size(); ++k) check_corner_angles(k);
    check_smooth_segments();
    // the corners some key opens, where f' vanishes: the antiderivative's fit weighs them up
    opt_.vanishing = vanishing_exponents(cage_, singular_, theta_);
    size_ = checked_refinement(file_, cage_, singular_, opt_);
  }

  double coordinate_columns() const override {
    return max_functions(opt_, static_cast<int>(cage_.z.size()), static_cast<int>(singular_.size()));
  }
  double precompute_bytes() const override {
    // the Dirichlet system, then the Hilbert coordinates of theta (k by 2p) and the boundary fit's
    // explicit Q (k by s) that every frame solves with, each held in the precompute and its cached copy
    return boundary_system_bytes(size_) + 2.0 * 16.0 * size_.k * (2.0 * double(singular_.size()) + double(size_.s));
  }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("conformal"));
    key.add(singular_.data(), sizeof(int) * singular_.size());
    key.add(static_cast<int64_t>(anchor_.point.has_value()));
    if (anchor_.point) {
      key.add(anchor_.point->real());
      key.add(anchor_.point->imag());
    }
    hash_refine_options(opt_, key);
    // only when given: an existing job's key is unchanged
    if (antiderivative_ != AntiderivativeMethod::boundary_integral) key.add(std::string_view("antiderivative eq4.7"));
  }

  void precompute(const Eigen::VectorXcd& points, Blob& cached) const override {
    // The coordinates at the points come from coordinates() (pre.coords stays empty).
    const ConformalPrecompute pre = build_conformal(cage_, singular_, opt_, Eigen::VectorXcd(), anchor_.point, antiderivative_);
    put_conformal_derivative_samples(cage_, pre.refined, points, cached);
    put_conformal_precompute(cached, "conformal.", pre);
  }
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    return generalized_cauchy(pre_.refined, points);
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    if (k_columns < 1 || double(k_columns) > coordinate_columns()) return "K has " + std::to_string(k_columns) + " columns";
    if (std::string m = conformal_derivative_samples_mismatch(cached, points, k_columns, singular_.size(), cage_.z.size());
        !m.empty())
      return m;
    if (std::string m = conformal_precompute_mismatch(cached, "conformal.", static_cast<int>(cage_.z.size())); !m.empty()) return m;
    // K's columns are the refined cage's functions
    if (k_columns != 2 * cached.rows("conformal.refined.z") + cached.rows("conformal.refined.singular")) return "K has " + std::to_string(k_columns) + " columns for the refined cage's functions";
    return "";
  }
  void load(const Blob& cached, nlohmann::json& summary) override {
    pre_ = get_conformal_precompute(cached, "conformal.");
    samples_ = get_conformal_derivative_samples(cached);
    summary["refinement"] = refinement_json(pre_.report);
    summary["singular"] = std::vector<int>(singular_.data(), singular_.data() + singular_.size());
    summary["placement"] = anchor_.point ? "anchor" : by_cage_ ? "fit to the target cage" : "fit to the source cage";
  }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXd theta = interpolate_keyed(times_.frames, theta_, times_.modes, frame);
    double residual = 0;
    const Eigen::VectorXcd c = frame_coefficients(frame, theta, &residual);
    quality["antiderivative_residual"] = residual;
    add_conformal_derivative_figures(samples_, c, theta, cage_.z.size(), quality);
    if (by_cage_) {  // the mapped cage vertices against the target
      const Eigen::VectorXcd target = interpolate_keyed(cage_keys_.times.frames, cage_keys_.target, cage_keys_.times.modes, frame);
      const Eigen::ArrayXd d = (pre_.vertex_coords * c - target).array().abs();
      quality["vertex_error_mean"] = d.mean();
      quality["vertex_error_max"] = d.maxCoeff();
    }
    return c;
  }

  int function_count() const override {
    return build_conformal(cage_, singular_, opt_, Eigen::VectorXcd(), anchor_.point).refined.functions;
  }
  std::string function_noun() const override { return "generalized Cauchy coordinates"; }
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    const ConformalPrecompute pre = build_conformal(cage_, singular_, opt_, Eigen::VectorXcd(), anchor_.point);
    if (j >= pre.refined.functions)
      throw JobError(file_, "", "--function " + std::to_string(j) + ": the refined cage has " +
                                    std::to_string(pre.refined.functions) + " functions");
    return field_on_grid(cage_, origin, step, w, h, [&](const Eigen::VectorXcd& pts) {
      return Eigen::VectorXcd(generalized_cauchy(pre.refined, pts).col(j));
    });
  }
  // f' of the map written, D c (planar_conformal_derivative.hpp)
  bool offers_derivative() const override { return true; }
  Eigen::VectorXcd derivative(const Eigen::VectorXcd& points, int frame) const override {
    const Eigen::VectorXd theta = interpolate_keyed(times_.frames, theta_, times_.modes, frame);
    return conformal_frame_derivative(pre_.refined, frame_coefficients(frame, theta, nullptr), points);
  }

 private:
  /// The frame's coefficients c from its angles theta, placed by the anchor or the cage fit (4.7.2).
  Eigen::VectorXcd frame_coefficients(int frame, const Eigen::VectorXd& theta, double* residual) const {
    Placement pl;
    if (anchor_.point) {
      pl.mode = Placement::Mode::anchor;
      conformal_anchor_at(anchor_, times_, frame, pl.target, pl.scale);
    } else {
      pl.mode = Placement::Mode::fit_cage;
      pl.cage = by_cage_ ? interpolate_keyed(cage_keys_.times.frames, cage_keys_.target, cage_keys_.times.modes, frame) : cage_.z;
    }
    return conformal_coefficients(pre_, theta, pl, residual);
  }

  void read_singular(const JsonObject& top) {
    if (auto s = top.find("singular")) {
      singular_path_ = s->path();
      for (const JsonValue& e : s->elements()) singular_given_.push_back(e.as_int());
      if (singular_given_.empty()) s->fail("expected at least one singular vertex");
    }
  }

  /// Singular vertices: given in input order, used in cage order; a target cage makes every vertex
  /// singular unless the job lists them. @return the singular vertices as given (input indices)
  std::set<int> bind_singular(const Cage& cage) {
    const int n = static_cast<int>(cage.z.size());
    std::set<int> seen;
    std::vector<int> sing;
    for (size_t i = 0; i < singular_given_.size(); ++i) {
      const int v = singular_given_[i];
      const std::string at = singular_path_ + "/" + std::to_string(i);
      if (v < 0 || v >= n)
        throw JobError(file_, at, "vertex " + std::to_string(v) + " is out of range: the cage has " + std::to_string(n) +
                                      " vertices (0.." + std::to_string(n - 1) + ")");
      if (!seen.insert(v).second) throw JobError(file_, at, "vertex " + std::to_string(v) + " is listed twice");
      sing.push_back(cage_index(cage, v));
    }
    if (sing.empty())
      for (int v = 0; v < n; ++v) sing.push_back(v);
    std::sort(sing.begin(), sing.end());
    singular_ = Eigen::Map<Eigen::VectorXi>(sing.data(), static_cast<Eigen::Index>(sing.size()));
    return seen;
  }

  /// Key k's angles from its target cage (4.7.2), unwrapped against the previous key's.
  Eigen::VectorXd cage_key_theta(size_t k) const {
    const int n = static_cast<int>(cage_.z.size());
    const std::vector<double>& tg = tension_given_[k];
    Eigen::VectorXd tension;  // empty: all straight
    if (!tg.empty()) {
      if (static_cast<int>(tg.size()) != n)
        throw JobError(file_, tension_paths_[k], "has " + std::to_string(tg.size()) + " tensions; the cage has " +
                                                     std::to_string(n) + " edges");
      // Input edge e runs input vertices e -> e+1; reversed, it is cage edge n - 2 - e.
      tension.resize(n);
      for (int e = 0; e < n; ++e) tension[cage_.was_clockwise ? ((2 * n - 2 - e) % n) : e] = tg[static_cast<size_t>(e)];
    }
    Eigen::VectorXd th = prescribe([&] {
      return theta_from_target_cage(cage_, singular_, cage_keys_.target[k], tension, "");
    }, cage_keys_.paths[k] + "/cage");
    // A cage holds directions, not turns: unwrap against the previous key, so that keys blend
    // along the shorter way round, unless the key says how far its edges turned (edge_angles).
    if (!edge_angles_[k].empty())
      th.array() += 2 * kPi * static_cast<double>(edge_angle_turns(cage_, cage_keys_.target[k], edge_angles_[k], file_,
                                                                   cage_keys_.paths[k] + "/edge_angles"));
    else if (k > 0)
      th += (2 * kPi) * ((theta_[k - 1] - th) / (2 * kPi)).array().round().matrix();
    return th;
  }

  /// A handle key's angles (4.7.1): rotate and open at singular vertices, in degrees, absolute and
  /// unwrapped (1080 is three full turns, never reduced modulo 360).
  Eigen::VectorXd handle_key_theta(const HandleKey& hk, const std::set<int>& singular_input) const {
    std::vector<RotationalHandle> handles;
    std::set<int> named;
    for (size_t j = 0; j < hk.vertex.size(); ++j) {
      const int v = hk.vertex[j];
      if (!singular_input.count(v))
        throw JobError(file_, hk.paths[j] + "/vertex", "vertex " + std::to_string(v) + " is not singular (see " +
                                                           singular_path_ + ")");
      if (!named.insert(v).second)
        throw JobError(file_, hk.paths[j] + "/vertex", "vertex " + std::to_string(v) + " has two handles in one key");
      handles.push_back({cage_index(cage_, v), hk.rotate[j] * kDegree, hk.open[j] * kDegree});
    }
    return prescribe([&] { return theta_from_handles(cage_, singular_, handles, ""); },
                     hk.paths.empty() ? "/keys" : hk.paths.front());
  }

  // A conformal map keeps orientation: a target cage running the other way round than the cage (a
  // mirror image, or the cage turned inside out) prescribes a boundary that winds backwards, which
  // no map of the interior can have (its frames fold, with exit 0 before this check).
  void check_target_orientation() const {
    for (size_t k = 0; k < cage_keys_.target.size(); ++k) {
      // about its first vertex and scaled: the area of a target at 1e200 px overflows to inf - inf
      const Eigen::VectorXcd& t = cage_keys_.target[k];
      const Eigen::VectorXcd rel = t.array() - t[0];
      const double scale = rel.cwiseAbs().maxCoeff();
      if (!(scale > 0) || !(signed_area(rel / scale) > 0))
        throw JobError(file_, cage_keys_.paths[k] + "/cage",
                       "runs the other way round than the cage (a mirror image of it, or turned inside out): a "
                       "conformal map keeps orientation and cannot reach it");
    }
  }

  // At singular vertex i of interior angle alpha, the image corner of angles th is beta = alpha -
  // (theta^+ - theta^-) (thesis 4.3.1, corner_exponents): f ~ (z - z_j)^(beta / alpha) is a map only
  // for beta in (0, 360] degrees. @return the first singular index whose corner is not, or -1
  Eigen::Index bad_corner(const Eigen::VectorXd& th, double& alpha, double& beta) const {
    for (Eigen::Index i = 0; i < singular_.size(); ++i) {
      alpha = interior_angle(cage_.z, singular_[i]);
      beta = alpha - (th[2 * i + 1] - th[2 * i]);
      if (!(beta > 1e-9 && beta <= 2 * kPi + 1e-9)) return i;
    }
    return -1;
  }

  std::string corner_message(Eigen::Index i, double alpha, double beta) const {
    char m[240];
    std::snprintf(m, sizeof m,
                  "the corner at vertex %d (interior angle %.6g degrees) becomes %.6g degrees; a conformal map "
                  "needs an angle above 0 and at most 360",
                  cage_index(cage_, singular_[i]), alpha / kDegree, beta / kDegree);
    return m;
  }

  // A corner opened past a full turn, or closed past zero, is refused at the handle (or the target
  // vertex) that asks for it. Linear and step keys give frames whose corners lie between the keys'.
  void check_corner_angles(size_t k) const {
    double alpha = 0, beta = 0;
    const Eigen::Index i = bad_corner(theta_[k], alpha, beta);
    if (i < 0) return;
    const int input = cage_index(cage_, singular_[i]);  // the vertex as the job numbers it
    std::string at = by_cage_ ? cage_keys_.paths[k] + "/cage/" + std::to_string(input) : "/keys/" + std::to_string(k);
    if (!by_cage_)
      for (size_t j = 0; j < handle_keys_[k].vertex.size(); ++j)
        if (handle_keys_[k].vertex[j] == input) at = handle_keys_[k].paths[j] + "/open";
    throw JobError(file_, at, corner_message(i, alpha, beta));
  }

  // A smooth segment is a cubic through its keys and may overshoot them: check the corners at the
  // frames (integers, the only ones rendered) where a corner's angle is extreme, naming the key's mode.
  void check_smooth_segments() const {
    for (size_t k = 0; k + 1 < theta_.size(); ++k) {
      if (times_.modes[k] != KeyInterpolation::kSmooth) continue;
      for (const double f : smooth_opening_extremes(times_, theta_, singular_.size(), k)) {
        double alpha = 0, beta = 0;
        const Eigen::Index i = bad_corner(interpolate_keyed(times_.frames, theta_, times_.modes, f), alpha, beta);
        if (i >= 0)
          throw JobError(file_, mode_paths_[k],
                         "smooth keys overshoot at frame " + std::to_string(static_cast<long long>(f)) + ": " +
                             corner_message(i, alpha, beta) + " (use linear keys here, or more keys)");
      }
    }
  }

  // Graded refinement toward the corners whose angle some key changes (changed_corners): a target
  // cage makes every vertex singular, and grading toward all of them multiplies s where only the
  // changed corners need it (docs/PERFORMANCE_HISTORY.md, "Conformal grading").
  void grade_changed_corners() {
    if (opt_.mode == RefineOptions::Mode::uniform || !opt_.corners.empty()) return;
    opt_.corners = changed_corners(cage_, singular_, theta_);
  }

  // Angle prescription errors of 9b's library name no field: name the key.
  template <class F>
  Eigen::VectorXd prescribe(F&& f, const std::string& at) const {
    try {
      return f();
    } catch (const InputError& e) {
      throw JobError(file_, at, e.what());
    }
  }

  std::string file_;
  RefineOptions opt_;
  AntiderivativeMethod antiderivative_ = AntiderivativeMethod::boundary_integral;  ///< "antiderivative"
  PlanarKeyTimes times_;
  std::vector<std::string> mode_paths_;  ///< per key, the field its mode comes from
  std::vector<int> singular_given_;
  std::string singular_path_ = "/singular";
  ConformalAnchor anchor_;
  bool by_cage_ = true;
  CageKeys cage_keys_;
  std::vector<std::vector<double>> tension_given_;
  std::vector<std::string> tension_paths_;
  std::vector<std::vector<double>> edge_angles_;  ///< per cage key, in degrees, or empty
  std::vector<HandleKey> handle_keys_;
  // bound
  Cage cage_;
  Eigen::VectorXi singular_;
  RefinementSize size_;  ///< the largest refinement the precompute may solve
  std::vector<Eigen::VectorXd> theta_;  ///< per key, 2p unwrapped radians
  // loaded
  ConformalPrecompute pre_;
  ConformalDerivativeSamples samples_;
};

}  // namespace

std::unique_ptr<PlanarMethod> make_conformal_method(PlanarMethodFields& fields) {
  return std::make_unique<ConformalMethod>(fields);
}

}  // namespace deform
