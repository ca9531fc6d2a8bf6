#pragma once
// `deform export`: precomputed data for other tools.
#include <string>

#include "job/job.hpp"
#include "pipeline/stage_cache.hpp"

namespace deform {

/// Harmonic influence fields (#V by #bones) of a skeletal job as DMAT (libigl's format).
void export_weights(const Job& job, StageCache& cache, const std::string& path);

/// One coordinate function of a planar job over the cage interior as EXR (re, im, abs + preview):
/// k_j for cauchy-green, the Szegő-corrected sum_k C_k M_kj for szego, the P2P function of control
/// point j for p2p, the MLS coordinate of control j for mls.
///
/// @param function    j, 0-based (a cage vertex, or a control point for p2p / mls)
/// @param resolution  pixels along the longer side of the cage's bounding box
void export_coordinate_function(const Job& job, int function, int resolution, const std::string& path);

}  // namespace deform
