#pragma once
// Job fields shared by the chapter-4 methods (conformal, harmonic, riemann): the discretisation of
// the boundary (`refine`, `samples`, `tolerance`) and what the refinement reached, for the report.
#include <complex>
#include <nlohmann/json.hpp>

#include "conformal/auto_refine.hpp"
#include "conformal/refined_cage.hpp"
#include "core/blob.hpp"
#include "core/content_hash.hpp"
#include "planar_job/planar_method.hpp"

namespace deform {

/// Read `"refine"` ("automatic", or {"mode": "automatic" | "uniform" | "graded", "pieces", "levels",
/// "ratio", "max_functions"}), `"samples"` (boundary samples per piece) and `"tolerance"` (the
/// boundary residual the automatic refinement must reach). @throws JobError at the field
RefineOptions read_refine_options(PlanarMethodFields& fields);

/// Adds every refinement option to a cache key.
void hash_refine_options(const RefineOptions& opt, ContentHash& key);

/// An upper bound of the functions s the options can produce on an n-vertex cage with p singular
/// vertices (the columns of the coordinate matrix), for the memory estimate.
double max_functions(const RefineOptions& opt, int n, int p);

/// The largest refinement the options solve on `cage` with these singular vertices (largest_refinement),
/// checked before any precompute, in validate as in run: an automatic refinement whose smallest
/// candidate (one uniform piece per cage edge, s = 2 n + p) is already past max_functions is refused,
/// not solved past the limit (a 1,000-vertex cage, every vertex singular, ran at s = 3,000 for 240 s).
/// @throws JobError naming `file`'s /refine/max_functions
RefinementSize checked_refinement(const std::string& file, const Cage& cage, const Eigen::VectorXi& singular,
                                  const RefineOptions& opt);

/// The report's "refinement" object: mode, pieces, levels, r, p, s, k, residual, tolerance, met,
/// and every candidate the automatic mode tried.
nlohmann::json refinement_json(const RefinementReport& r);

/// Warn, naming `file`'s /tolerance and /refine, for every refinement report in a method's summary
/// (the objects under "refinement" and "derivative_refinement", as refinement_json writes them) whose
/// automatic mode did not meet its tolerance. Warnings only: the best candidate is used.
void warn_unmet_tolerance(const std::string& file, const nlohmann::json& summary);

/// Store / restore a refinement report in a cached blob (as JSON text under `name`).
void put_report(Blob& blob, const std::string& name, const RefinementReport& r);
nlohmann::json get_report(const Blob& blob, const std::string& name);
/// Why the report under `name` is not one put_report wrote (absent, no JSON, a field missing), or "".
std::string report_mismatch(const Blob& blob, const std::string& name);

/// Store / restore a refined cage in a cached blob, entries prefixed by `prefix`.
void put_refined_cage(Blob& blob, const std::string& prefix, const RefinedCage& rc);
RefinedCage get_refined_cage(const Blob& blob, const std::string& prefix);

/// Why the refined cage stored under `prefix` cannot be one of an n-vertex cage, or "": every entry
/// present, of its type and shape, finite, indices in range, s = 2 r + p (a loaded entry's checksum
/// says nothing of this; an index past the refined vertices would be read out of bounds).
std::string refined_cage_mismatch(const Blob& blob, const std::string& prefix, int n);

}  // namespace deform
