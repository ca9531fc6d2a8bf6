#pragma once
// Colours of the influence fields for pictures (`deform export weights -o W.ply`): thesis Figure 2.1
// colours every field at once, each bone a colour and each vertex the weight-blended mixture.
#include <Eigen/Core>

namespace deform {

/// Per-vertex colours of the weights.
///
/// bone < 0 (all bones): colour = sum_b w_b * index_colour(b), clamped to [0, 1] per channel (Fig.
/// 2.1: a vertex bound to one bone alone has that bone's colour). bone >= 0: viridis of w_bone
/// (weights 0..1, the palette's full range).
/// Channels are rounded to 8 bits: round(255 * c).
///
/// @param W     #V by #B weights (rows sum to 1)
/// @param bone  -1 for all bones, else 0 <= bone < #B
/// @return      #V by 3 colours 0..255
/// @throws InternalError for bone >= #B (callers check --bone)
Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> weight_colours(const Eigen::MatrixXd& W, int bone);

}  // namespace deform
