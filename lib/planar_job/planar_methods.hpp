#pragma once
// The registry of planar methods (planar_methods.cpp: one line per method): a job's "method" names an
// entry, whose maker reads the method's own fields and keys into its unit (planar_method.hpp).
#include <memory>
#include <string>
#include <vector>

#include "job/job.hpp"
#include "planar_job/planar_method.hpp"

namespace deform {

/// How a registry entry makes its unit: reads the method's fields and keys from `fields`.
using PlanarMethodMaker = std::unique_ptr<PlanarMethod> (*)(PlanarMethodFields& fields);

/// The method a planar job names, with its fields and keys read (and unknown fields refused).
/// @throws JobError at /method for a name the registry does not know, or at the bad field
std::unique_ptr<PlanarMethod> make_planar_method(const Job& job);

/// The names of the registry, in its order.
std::vector<std::string> planar_method_names();

/// Adds a method to the registry (for extensions and tests; the methods of deform are the lines of
/// planar_methods.cpp). Not thread-safe: call before any job is read.
/// @throws InternalError for a name already registered
void register_planar_method(const char* name, PlanarMethodMaker make);

}  // namespace deform
