#pragma once
// Where smooth conformal angle keys may overshoot: a smooth segment is a cubic through its keys, so a
// corner's opening theta^+ - theta^- can pass beyond both keys' values between them. The conformal
// unit checks the corners at the frames returned here (the only ones rendered are integers).
#include <Eigen/Core>
#include <vector>

#include "planar_job/planar_method.hpp"

namespace deform {

/// The integer frames strictly inside segment k next to an extremum of some corner's opening: each
/// opening is a cubic there, whose extremes over the integers lie beside its critical points (found
/// from four samples, so a segment of any length costs no loop over its frames).
///
/// @param times    the keys' frames and modes (segment k runs from key k to key k+1)
/// @param theta    per key, 2c angles: corner i's (theta^-, theta^+) at rows 2i, 2i+1
/// @param corners  c, the singular vertices
/// @param k        segment index, 0 <= k < #keys - 1
/// @return         frames (possibly repeated) where some corner's opening may be extreme
std::vector<double> smooth_opening_extremes(const PlanarKeyTimes& times, const std::vector<Eigen::VectorXd>& theta,
                                            Eigen::Index corners, size_t k);

}  // namespace deform
