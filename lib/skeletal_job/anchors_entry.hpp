#pragma once
// The layout of the anchors stage's cache entry ("skeletal-anchors"): anchor faces with their kinds
// and errors, example poses, anchor values, the truncated harmonic bases (CSR) and the selection's
// figures.
#include <string>

#include "core/blob.hpp"
#include "skeletal_job/skeletal_anchors.hpp"

namespace deform {

/// The entry of `a` (timings are not stored: a hit reports 0).
Blob anchors_to_blob(const ContextAnchors& a);

/// Why a loaded entry does not fit a job of `faces` faces, `examples` examples and `bones` bones, or
/// "" (a valid checksum says nothing of that): every index addresses faces, anchors and encoded
/// values, so each is bounded here, and a misfit is recomputed, never used.
std::string anchors_mismatch(const Blob& b, int faces, int examples, int bones);

/// The anchors of an entry that anchors_mismatch accepted.
ContextAnchors anchors_from_blob(const Blob& b);

}  // namespace deform
