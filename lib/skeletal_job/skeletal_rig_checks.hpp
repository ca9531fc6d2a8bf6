#pragma once
// The checks of a skeletal rig made once, by the precompute, and shared with `validate`, so that
// `validate` exit 0 means `run` will not refuse the rig.
#include "job/job.hpp"
#include "skeletal_job/skeletal_inputs.hpp"

namespace deform {

/// Refuse a rig the skeletal precompute would refuse: `root` out of range or without a handle vertex
/// (or no root bone with one), a connected component of the mesh that no handle reaches (its fields
/// are undefined) or that holds no vertex of the root bone's handle (the stitching cannot pin it).
///
/// @param job  a skeletal job
/// @param in   its loaded inputs
/// @return     the root bone the run will use
/// @throws JobError / InputError (exit 2)
int check_skeletal_rig(const Job& job, const SkeletalInputs& in);

}  // namespace deform
