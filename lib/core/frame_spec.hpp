#pragma once
// Farm frame specifications (DESIGN.md section 4): `1-100`, `1001-1100x2`, `1,3,7-9`, `-5--1`.
#include <string>
#include <vector>

namespace deform {

/// Parse a frame spec into the frames it names, in the order given, duplicates removed.
///
/// @param spec  comma-separated items `A`, `A-B` or `A-BxS` (S > 0 the step; A <= B); frames may be
///              negative (`-10--1`, `-3-4`)
/// @return      the frames, first occurrence order
/// @throws Error (exit 2) naming the bad item
std::vector<int> parse_frame_spec(const std::string& spec);

}  // namespace deform
