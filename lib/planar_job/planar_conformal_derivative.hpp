#pragma once
// The derivative f' of a conformal frame (thesis chapter 4, `"method": "conformal"`): the frame writes
// w = C(z) c, the generalized Cauchy coordinates (eq. 4.3) of its coefficients c, which fit f's
// boundary values (the antiderivative of f' = exp(h), eq. 4.6; or D c fit to f' itself with
// `antiderivative: "eq4.7"`). So f' of the map written is D(z) c, D the first-derivative coordinates
// (Appendix G): `deform export derivative` evaluates it at points, the frame's figures at the
// precompute's samples: |f'| over the shape and arg f' along the edges against the prescribed theta.
// D c differs from the prescribed exp(h) by the antiderivative's fit (quality.antiderivative_residual).
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "conformal/refined_cage.hpp"
#include "core/blob.hpp"
#include "planar/cage.hpp"

namespace deform {

/// f' of the frame at points: D(z) c.
/// @param refined  the precompute's refined cage, s functions
/// @param c        s coefficients of the frame (conformal_coefficients)
/// @param points   b points inside the cage (off the refined vertices, where D is singular)
/// @return         b values f'(points)
Eigen::VectorXcd conformal_frame_derivative(const RefinedCage& refined, const Eigen::VectorXcd& c,
                                            const Eigen::VectorXcd& points);

/// The derivative coordinates the frame's figures sample, as the precompute caches them.
struct ConformalDerivativeSamples {
  Eigen::MatrixXcd D1;         ///< q by s at the shape's derivative sample (derivative_sample_points)
  Eigen::MatrixXcd edge_D1;    ///< e by s at edge samples in the middle 90% of their original edge
  Eigen::MatrixXd edge_S;      ///< e by 2p: theta (theta^- and theta^+ per singular vertex) at them
  Eigen::VectorXi edge_index;  ///< e: the original edge each edge sample lies on
};

/// Put "D1", "edge.D1", "edge.S" and "edge.index" into the precompute.
/// @param cage     the job's cage, n vertices
/// @param refined  the precompute's refined cage
/// @param points   m shape points
void put_conformal_derivative_samples(const Cage& cage, const RefinedCage& refined, const Eigen::VectorXcd& points,
                                      Blob& cached);

/// Why the cached samples do not fit (PlanarMethod::cached_mismatch), or "".
/// @param points     m, the shape points; @param k_columns s; @param singular p; @param edges n
std::string conformal_derivative_samples_mismatch(const Blob& cached, int64_t points, int64_t k_columns,
                                                  int64_t singular, int64_t edges);

ConformalDerivativeSamples get_conformal_derivative_samples(const Blob& cached);

/// The frame's figures into `quality`: min_abs_derivative, max_abs_derivative (over D1 c) and
/// edge_direction_error_deg (per original edge, the largest |arg f' - theta| in degrees) and its max.
/// @param c      s coefficients; @param theta  2p prescribed angles of the frame; @param edges  n
void add_conformal_derivative_figures(const ConformalDerivativeSamples& s, const Eigen::VectorXcd& c,
                                      const Eigen::VectorXd& theta, Eigen::Index edges, nlohmann::json& quality);

}  // namespace deform
