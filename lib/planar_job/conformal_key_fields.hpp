#pragma once
// The key contents of `"method": "conformal"` read as given (thesis 4.7): a target-cage key's per-edge
// tensions (4.7.2) and a handle key's rotational handles (4.7.1). The unit binds them to the cage.
#include <string>
#include <vector>

#include "job/json_reader.hpp"

namespace deform {

/// A key's handles as given: input vertex indices, angles in degrees.
struct HandleKey {
  std::vector<int> vertex;
  std::vector<double> rotate, open;
  std::vector<std::string> paths;  ///< per handle, "/keys/k/handles/j"
};

/// A target-cage key's "tension": one per input edge, INFINITY for null (a straight edge); empty
/// when the key gives none (all straight).
/// @throws JobError at the entry for a tension < 0
std::vector<double> read_tensions(JsonObject& key);

/// A handle key's "handles": [{"vertex": v, "rotate": degrees, "open": degrees}, ...].
/// @param singular_count  how many singular vertices the job lists (each takes one handle at most)
/// @throws JobError at the field for more handles than singular vertices or an unknown field
HandleKey read_handle_key(JsonObject& key, size_t singular_count);

}  // namespace deform
