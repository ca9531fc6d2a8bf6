#pragma once
// The anchors stage of the context method (thesis 2.3.3-2.5): load and encode the examples, choose
// the anchor faces, precompute the harmonic bases. Its own stage-cache entry ("skeletal-anchors"),
// keyed by the rest mesh, handles, cut-off, the examples' contents, the anchor budget and tolerance,
// the skeleton, the pin mode and the root bone (the vertex fit runs through the Poisson rig).
// Part of the context method (skeletal_method_context.cpp).
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "skeletal_job/context_examples.hpp"
#include "skeletal_job/skeletal_precompute.hpp"
#include "stage_cache/stage_cache.hpp"
#include "skinning/skeletal_deformer.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// What the anchors stage stores: 9 x D x #A scalars plus the bases.
struct ContextAnchors {
  int examples = 0;             ///< D
  Eigen::MatrixXd poses;        ///< D by 3#B example poses (relative rotation vectors, bone-major)
  std::vector<int> faces;       ///< #A anchor faces
  std::vector<double> error;    ///< #A error when chosen (radians / Frobenius; 0 for seeds)
  std::vector<char> kind;       ///< #A 's' seed, 'r' rotation, 'k' skew
  Eigen::MatrixXd values;       ///< D*#A by 9: example j's anchor i at row j*#A + i (example_encoding layout)
  SparseWeights bases;          ///< #F rows of (anchor index, u_i(face)), truncated (section 2.5)
  double rotation_error = 0;    ///< max reconstruction error of the rotations after selection (radians)
  double skew_error = 0;        ///< same for S (Frobenius)
  int rounds = 0;               ///< factorizations used by the selection
  double field_error = 0;       ///< relative_field_error of the selection's interpolation when it stopped
  double stored_field_error = 0;///< same for what a frame uses: the truncated bases and fitted values
  bool tolerance_met = false;   ///< the job's anchors.tolerance was given and field_error <= it
  double stage_ms = 0;          ///< encode + select + bases (0 on a cache hit)
  double select_ms = 0;         ///< the greedy selection alone, wall clock (0 on a cache hit)
  double select_cpu_ms = 0;     ///< same, process CPU time (all threads): the figure a loaded machine distorts least
  double fit_ms = 0;            ///< the anchor values' vertex-space fit, all examples, wall clock (0 on a cache hit)
  double fit_rms_start = 0;     ///< largest over examples of the stitched example's RMS vertex error (mean translation
                                ///< removed, over the rest bounding-box diagonal) with the field-space fit (0 on a cache hit)
  double fit_rms = 0;           ///< same after the vertex-space fit (0 on a cache hit)
};

/// Run (or load from the cache) the anchors stage.
///
/// @param spec  the job's examples and anchor budget
/// @param pre   the shared precompute (rest mesh, skeleton, handles, cut-off)
/// @param rig   the Poisson rig of the precompute (face rotations of the example poses)
/// @throws JobError / InputError for bad examples (connectivity, vertex count, bone count, a pose equal
///         to the rest pose, degenerate or inverted faces)
ContextAnchors context_anchors(const ContextSpec& spec, const SkeletalPrecompute& pre, const SkeletalDeformer& rig,
                               StageCache& cache);

/// The figures of the selection, under one set of names for the run report (prefixed "anchor_") and
/// `deform export anchors`: stored_scalars, rotation_error, skew_error, field_error,
/// stored_field_error, and tolerance_met when the job gives a tolerance.
nlohmann::json anchor_figures(const ContextAnchors& a, const ContextSpec& spec);

/// `deform export anchors`: the chosen faces with their errors and kinds, and anchor_figures, as JSON.
/// @param faces  #F of the rest mesh
void write_anchors_export(const ContextAnchors& a, const ContextSpec& spec, int faces, const std::string& path);

}  // namespace deform
