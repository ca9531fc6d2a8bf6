#pragma once
// The two ways to prescribe the angular factor theta on the boundary (thesis 4.7): rotational
// handles at the singular vertices (4.7.1) and a target cage (4.7.2). theta is the change of the
// tangent direction, 0 for the identity; it is linear in arc length between consecutive singular
// vertices, so 2p values define it: theta[2i] = theta^- just before singular vertex singular[i]
// (ascending cage order), theta[2i+1] = theta^+ just after it. Values are unwrapped radians (a
// rotation of three full turns is 6 pi, never reduced modulo 2 pi), so keyframes blend linearly
// (4.3.3) through any number of turns.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "planar/cage.hpp"

namespace deform {

/// One rotational handle (4.7.1).
struct RotationalHandle {
  int vertex = 0;     ///< cage vertex index (cage order), must be singular
  double rotate = 0;  ///< radians, added to both tangents: the corner turns rigidly
  double open = 0;    ///< radians, widens the interior corner angle: theta^- += open/2, theta^+ -= open/2
};

/// theta from rotational handles; singular vertices without a handle keep theta = 0.
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p singular vertex indices (ascending, see check_singular)
/// @param handles   at most one handle per singular vertex
/// @param where     source name for the messages (file or JSON path)
/// @return          2p angles
/// @throws InputError(where, ...) for a handle at a vertex that is not singular, two handles at one
///         vertex, or a non-finite angle
Eigen::VectorXd theta_from_handles(const Cage& cage, const Eigen::VectorXi& singular,
                                   const std::vector<RotationalHandle>& handles, const std::string& where = "");

/// The rotation of every edge from the source to the target direction, unwrapped along the cage:
/// edge 0 the short way (in (-pi, pi]), edge e that of edge e-1 plus the difference of the target's
/// and the source's turning angles at vertex e. theta_from_target_cage builds theta from these; a
/// key that turns the cage by full turns adds 2 pi k to all of them.
///
/// @param cage    n vertices, counter-clockwise
/// @param target  n target vertices in cage order, no zero-length edge (theta_from_target_cage checks)
/// @return        n radians, edge e running z_e -> z_{e+1}
Eigen::VectorXd target_edge_rotations(const Cage& cage, const Eigen::VectorXcd& target);

/// theta from a target cage (4.7.2): each edge's rotation from source to target direction, unwrapped
/// along the cage (the rotation of edge e is that of edge e-1 plus the difference of the target's
/// and the source's turning angles at vertex e), so straight target edges with those directions
/// result where both ends are singular. With a finite tension t_e >= 0, edge e's end tangents turn by
/// -/+ beta_e, beta_e = (exterior angles of the target at the edge's two ends) / (4 (1 + t_e)): theta
/// grows linearly along the edge, bending it into an approximately circular arc that relaxes both
/// corners (the exact arc where |f'| is constant along the edge).
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p singular vertex indices (ascending)
/// @param target    n target vertices in cage order (see orient_like)
/// @param tension   n per-edge tensions (edge e runs z_e -> z_{e+1}), +inf = straight; or empty (all straight)
/// @param where     source name for the messages
/// @return          2p angles
/// @throws InputError(where, ...) for a wrong vertex or tension count, non-finite values, a negative
///         tension or a zero-length target edge
Eigen::VectorXd theta_from_target_cage(const Cage& cage, const Eigen::VectorXi& singular,
                                       const Eigen::VectorXcd& target, const Eigen::VectorXd& tension,
                                       const std::string& where = "");

/// The singular vertices where some key changes the corner angle by more than `threshold` of itself:
/// there f' ~ r^gamma, gamma = -(theta^+ - theta^-) / alpha (alpha the interior angle, thesis 4.3.1),
/// which uniform pieces cannot follow, so graded refinement belongs there (RefineOptions::corners).
/// The default 0.1 leaves to the uniform pieces a corner opened or closed by a tenth of its angle at
/// most (the bar-to-triangle sinusoid's vertices: |gamma| <= 0.055; its bar corners and apex: 0.23
/// to 1.43).
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p singular vertex indices (ascending)
/// @param keys      per key, 2p angles (theta_from_handles / theta_from_target_cage)
/// @return          cage vertex indices, ascending (possibly empty)
std::vector<int> changed_corners(const Cage& cage, const Eigen::VectorXi& singular,
                                 const std::vector<Eigen::VectorXd>& keys, double threshold = 0.1);

/// Per cage vertex, the largest exponent gamma > 0 of f' ~ r^gamma that some key gives there: the
/// corners a key opens (a bar corner flattened onto a triangle's side: gamma = 1.43), where f'
/// vanishes and its direction, the image edge's, is only as good as the fit relative to |f'|
/// (RefineOptions::vanishing, build_conformal). In-between frames blend theta, so their exponents
/// lie between the keys' (4.3.3).
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p singular vertex indices (ascending)
/// @param keys      per key, 2p angles
/// @param threshold smallest exponent counted (as changed_corners: the sinusoid's vertices of the bar
///                  reach 0.055, and weighing all of them up costs the other edges accuracy)
/// @return          n exponents, 0 where f' does not vanish by more than r^threshold in any key
std::vector<double> vanishing_exponents(const Cage& cage, const Eigen::VectorXi& singular,
                                        const std::vector<Eigen::VectorXd>& keys, double threshold = 0.1);

}  // namespace deform
