#pragma once
// `deform report merge`: the per-chunk reports of a farm run combined into one report.json.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace deform {

/// The deepest nesting of arrays and objects a report may have (deform's own nest a few levels).
constexpr int kMaxReportDepth = 64;

/// Merge chunk reports (each as `deform run|solve` writes them) into one: the frames of all, sorted,
/// one entry per frame (a solved entry over a failed one over a skipped one, when a retried chunk
/// or overlapping chunks list a frame twice), the first precompute summary, the list of sources and
/// counts {frames, written, skipped, failed}.
///
/// @param files  report files, at least one
/// @throws InputError (exit 2) naming the file (and the JSON path) for an unreadable file or folder,
///         one that is not a deform report (nested deeper than kMaxReportDepth; `job`, `tool`,
///         `kind`, a frame entry's `frame`, `skipped` or `error` of the wrong type; a frame outside
///         int), or reports of different jobs
nlohmann::json merge_reports(const std::vector<std::string>& files);

}  // namespace deform
