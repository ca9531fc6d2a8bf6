#pragma once
// Farm frame specifications (docs/DESIGN.md section 4): `1-100`, `1001-1100x2`, `1,3,7-9`, `-5--1`.
#include <string>
#include <vector>

namespace deform {

/// One item of a frame spec: frames first, first+step, ... up to last.
struct FrameRange {
  long long first = 0, last = 0, step = 1;
  std::string item;  ///< the item as written, for messages
};

/// Parse a frame spec into its items without expanding them (a spec may name 1e7 frames; checking it
/// against a job's frames must not cost that much).
///
/// @param spec  comma-separated items `A`, `A-B` or `A-BxS` (S > 0 the step; A <= B); frames may be
///              negative (`-10--1`, `-3-4`)
/// @throws Error (exit 2) naming the bad item; an empty spec is refused
std::vector<FrameRange> parse_frame_ranges(const std::string& spec);

/// Parse a frame spec into the frames it names, in the order given, duplicates removed.
///
/// @param spec  as parse_frame_ranges
/// @return      the frames, first occurrence order
/// @throws Error (exit 2) naming the bad item
std::vector<int> parse_frame_spec(const std::string& spec);

/// Refuse frames of `spec` outside the frames a job defines, before anything runs: the message names
/// them (as ranges, at most a few) and the job's frames.
///
/// @param spec      a frame spec
/// @param lo, hi    the job's frames: the span lo..hi (poses or keys define a span); lo > hi = none
/// @param where     prefix of the message (e.g. "--frames" or "JOB: /frames")
/// @throws Error (exit 2)
void check_frames_defined(const std::string& spec, long long lo, long long hi, const std::string& where);

/// The shortest spec naming `frames` (ascending runs become `A-B`), e.g. {1,2,3,7} -> "1-3,7".
std::string format_frame_spec(const std::vector<int>& frames);

}  // namespace deform
