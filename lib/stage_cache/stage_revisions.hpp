#pragma once
// The algorithm revision of every cached stage. A stage's cache key carries its name, its revision
// and the tool version, so that a farm's shared cache filled before a numerical fix is never reused
// after it, while a release that changes nothing a stage computes keeps its entries (the version
// string alone would either keep stale entries between releases or throw every entry away).
//
// WHEN TO BUMP: change a stage's revision in the same commit as any change that alters the numbers
// it stores (its formulas, quadrature, solver, tolerances, the entries it writes or their layout),
// not for changes that only affect what is done with a loaded entry. Write why, one line per bump.
// A change to what a stage's key covers (a new input read) needs no bump: the key, and so the file
// name, changes by itself.
//
// The revision is also written into every entry's key record (StageCache::key_record, with the
// stage, the version and the key's 256-bit hash), and a load compares it: an entry of a stale
// revision copied over a current file is recomputed, not used. The Blob file format has its own
// version in its magic (core/blob.hpp, now 3: the key record); files of another version load as
// BlobLoad::kOtherFormat and are recomputed, never misread.

namespace deform {

struct StageId {
  const char* name;  ///< also the cache file's prefix
  int revision;
};

/// Planar coordinate matrices (Cauchy-Green K, |g'| samples D1, Szegő M, P2P P and Kc, MLS).
///   1: first revision with per-stage keys.
///   2: K from the method's coordinates() (Szegő, P2P, harmonic, Riemann products in fixed row blocks,
///      so that a blocked evaluation above --max-memory gives the same bytes); harmonic and Riemann
///      store their refined cage and coefficients.
///   3: conformal: the antiderivative's boundary fit weighs every piece equally (not by arc length);
///      grading toward the corners the keys change; edge-direction samples in the middle 90% of edges.
///   4: conformal: the antiderivative system stores Q's columns and R (entries antiderivative.q, .r)
///      instead of Householder reflectors; its fit weighs up the samples near corners a key opens
///      (f' vanishes there: RefineOptions::vanishing).
///   5: riemann: f from its log derivative h = log f' (anchors on the circle, segment integrals;
///      conformal/riemann_map.hpp) instead of eq. 4.9's (z - z0) exp(g): entries riemann.anchors,
///      .anchor_angles, .mobius and the report derivative_refinement; boundary_modulus_error is the
///      integrated derivative's.
///   6: riemann: blended with eq. 4.9 direct where the map does not crowd (riemann_map.hpp): entries
///      riemann.direct.refined.*, .direct.coefficients, .direct.error.
///   7: automatic refinement stops a candidate family when deeper grading does not pay or its
///      convergence cannot reach the tolerance (conformal/auto_refine.hpp): another choice, and
///      `tried` lists skipped candidates.
inline constexpr StageId kPlanarCoordinatesStage{"planar-coordinates", 7};

/// Skeletal harmonic influence fields W (eq. 2.1).
///   1: first revision with per-stage keys.
///   2: influence fields of meshes with 1M+ free vertices factored by CHOLMOD (other rounding than
///      SimplicialLDLT's): a 1M+ entry of revision 1 would give other bytes.
inline constexpr StageId kSkeletalFieldsStage{"skeletal-fields", 2};

/// Skeletal Poisson factor (eq. 2.3): the reduced cotangent Laplacian L_ff, L_fp and the LDLT
/// factor of L_ff (permutation, strictly lower L, 1/D), keyed by rest mesh, pins and pin mode.
///   1: first revision.
///   2: from kCholmodFromFreeVertices (1M) free vertices on, the factor is CHOLMOD's (another
///      ordering and rounding than SimplicialLDLT's): a 1M+ entry of revision 1 would give other bytes.
inline constexpr StageId kSkeletalPoissonStage{"skeletal-poisson", 2};

/// Context anchors (thesis 2.4-2.5): anchor faces, their encoded example values, harmonic bases;
/// keyed by everything the stage reads, the Poisson rig of its vertex fit included (skeleton, pin
/// mode, root bone: skeletal_anchors.cpp anchors_key).
///   1: first revision.
///   2: stats hold the relative field errors (selection, stored) and whether a tolerance was met.
///   3: anchor values fitted in area-weighted least squares (the Poisson stitch's norm).
///   4: then refined in vertex space at each example's pose (Gauss-Newton through the stitch).
inline constexpr StageId kSkeletalAnchorsStage{"skeletal-anchors", 4};

}  // namespace deform
