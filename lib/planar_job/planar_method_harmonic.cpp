// `"method": "harmonic"` (thesis 4.9): harmonic coordinates as the real parts of Hilbert coordinates.
// The map sum_i h_i(z) Q_i interpolates the target cage Q on the boundary but is not conformal (it
// may shear): the baseline chapter 4's conformal maps are compared with (Figure 4.9).
#include <memory>

#include "conformal/harmonic_coordinates.hpp"
#include "planar_job/planar_conformal_options.hpp"
#include "planar_job/planar_keys.hpp"
#include "planar_job/planar_method.hpp"
#include "planar/boundary_samples.hpp"

namespace deform {
namespace {

class HarmonicMethod : public PlanarMethod {
 public:
  explicit HarmonicMethod(PlanarMethodFields& f)
      : file_(f.job->file), keys_(read_cage_keys(f)), opt_(read_refine_options(f)) {}

  void bind(const Cage& cage) override {
    cage_ = cage;
    bind_cage_keys(keys_, cage, file_);
    check_ = sample_boundary(cage, 24);  // other samples than the fit's own
    size_ = checked_refinement(file_, cage, Eigen::VectorXi(), opt_);
  }
  double precompute_bytes() const override { return boundary_system_bytes(size_); }
  double coordinate_columns() const override {
    // K holds n columns; the precompute's generalized coordinates at the points hold s
    return max_functions(opt_, static_cast<int>(cage_.z.size()), 0);
  }
  void hash(ContentHash& key) const override {
    key.add(std::string_view("harmonic"));
    hash_refine_options(opt_, key);
  }

  void precompute(const Eigen::VectorXcd&, Blob& cached) const override {
    const HarmonicPrecompute hp = harmonic_coordinates(cage_, opt_, Eigen::VectorXcd());
    cached.put("Hb", Eigen::MatrixXd(harmonic_weights_at(hp, check_.w)));
    put_refined_cage(cached, "harmonic.refined.", hp.refined);
    cached.put("harmonic.hilbert", hp.hilbert);
    put_report(cached, "refinement", hp.report);
  }
  Eigen::MatrixXcd coordinates(const Eigen::VectorXcd& points) const override {
    return harmonic_weights_at(pre_, points).cast<std::complex<double>>();
  }
  std::string cached_mismatch(const Blob& cached, int64_t points, int64_t k_columns) const override {
    (void)points;
    if (k_columns != static_cast<int64_t>(cage_.z.size())) return "K has " + std::to_string(k_columns) + " columns for " + std::to_string(static_cast<int64_t>(cage_.z.size())) + " cage vertices";
    if (std::string m = refined_cage_mismatch(cached, "harmonic.refined.", static_cast<int>(cage_.z.size())); !m.empty()) return m;
    if (std::string m = report_mismatch(cached, "refinement"); !m.empty()) return m;
    const int64_t s = 2 * cached.rows("harmonic.refined.z") + cached.rows("harmonic.refined.singular");
    if (std::string m = cached.mismatch<Eigen::MatrixXcd>("harmonic.hilbert", s, static_cast<int64_t>(cage_.z.size())); !m.empty()) return m;
    // One row per check sample: the fit figures multiply Hb by the target and compare it row by row
    // with the samples (rows edited down read past the product, up past the samples).
    return cached.mismatch<Eigen::MatrixXd>("Hb", static_cast<int64_t>(check_.w.size()), static_cast<int64_t>(cage_.z.size()));
  }
  void load(const Blob& cached, nlohmann::json& summary) override {
    Hb_ = cached.get_d("Hb");
    pre_.refined = get_refined_cage(cached, "harmonic.refined.");
    pre_.hilbert = cached.get_cd("harmonic.hilbert");
    summary["refinement"] = get_report(cached, "refinement");
  }

  Eigen::VectorXcd coefficients(int frame, nlohmann::json& quality) const override {
    const Eigen::VectorXcd target = interpolate_keyed(keys_.times.frames, keys_.target, keys_.times.modes, frame);
    // The map on the boundary against the target cage at the same parameter (it interpolates it up
    // to the Dirichlet fit's residual).
    const Eigen::ArrayXd d = (Hb_ * target - sample_values(check_, target)).array().abs();
    quality["fit_mean"] = (d * check_.length.array()).sum() / check_.length.sum();
    quality["fit_max"] = d.maxCoeff();
    return target;
  }

  int function_count() const override { return static_cast<int>(cage_.z.size()); }
  std::string function_noun() const override { return "cage vertices"; }
  CoordinateField coordinate_field(int j, std::complex<double> origin, double step, int w, int h) const override {
    return field_on_grid(cage_, origin, step, w, h, [&](const Eigen::VectorXcd& pts) {
      return Eigen::VectorXcd(harmonic_coordinates(cage_, opt_, pts).weights.col(j).cast<std::complex<double>>());
    });
  }

 private:
  std::string file_;
  CageKeys keys_;
  RefineOptions opt_;
  Cage cage_;
  RefinementSize size_;  ///< the largest refinement the precompute may solve
  BoundarySamples check_;
  Eigen::MatrixXd Hb_;
  HarmonicPrecompute pre_;  // refined cage and Hilbert coefficients, from load() (no weights)
};

}  // namespace

std::unique_ptr<PlanarMethod> make_harmonic_method(PlanarMethodFields& fields) {
  return std::make_unique<HarmonicMethod>(fields);
}

}  // namespace deform
