#pragma once
// Mathematical constants shared by every module (one definition, so that no file carries its own
// digits of pi).

namespace deform {

/// pi to the double nearest it (the same value as M_PI, which is not standard C++).
constexpr double kPi = 3.14159265358979323846;

}  // namespace deform
