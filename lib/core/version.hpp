#pragma once
namespace deform {
/// The tool version; part of every stage-cache key, so a new version never trusts old caches.
inline const char* version() { return DEFORM_VERSION; }
}  // namespace deform
