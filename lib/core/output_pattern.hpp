#pragma once
// Output file patterns with a frame token (docs/DESIGN.md section 4): a lone `#` pads to 4 digits and
// a run of n `#` to n digits, `@` runs pad to one digit per `@`, printf `%0Nd` / `%d`.
#include <string>

namespace deform {

/// True if the pattern holds a frame token (`#`, `@` or `%d`/`%0Nd`).
bool has_frame_token(const std::string& pattern);

/// Replace the pattern's frame token by `frame` (negative frames keep their sign before the padding,
/// as farm tools print them: -0005). A pattern without a token is returned as is.
/// @throws Error (exit 2) for a pattern with more than one token or a malformed `%` token
std::string expand_frame_pattern(const std::string& pattern, int frame);

}  // namespace deform
