#pragma once
// The registry of skeletal methods (skeletal_methods.cpp: one line per method): a job's "method" names
// an entry, whose maker reads the method's own fields into its unit (skeletal_method.hpp).
#include <memory>
#include <string>
#include <vector>

#include "job/job.hpp"
#include "skeletal_job/skeletal_method.hpp"

namespace deform {

/// How a registry entry makes its unit: reads the method's fields from `fields` (and nothing else).
using SkeletalMethodMaker = std::unique_ptr<SkeletalMethod> (*)(SkeletalMethodFields& fields);

/// The method a skeletal job names, with its fields read (and unknown fields refused).
/// @throws JobError at /method for a name the registry does not know, or at the bad field
std::unique_ptr<SkeletalMethod> make_skeletal_method(const Job& job);

/// The names of the registry, in its order.
std::vector<std::string> skeletal_method_names();

/// Adds a method to the registry (for extensions and tests; the methods of deform are the lines of
/// skeletal_methods.cpp). Not thread-safe: call before any job is read.
/// @throws InternalError for a name already registered
void register_skeletal_method(const char* name, SkeletalMethodMaker make);

}  // namespace deform
