#pragma once
// Quaternion arithmetic for the attitude laws, on plain arrays (w, x, y, z)
// as cot_sensing holds them: controllers/ links only the standard library.

#include <array>

namespace cot::controllers {

using Quaternion = std::array<double, 4>;  // w, x, y, z
using Vector3 = std::array<double, 3>;

// a·b
Quaternion multiply(const Quaternion& a, const Quaternion& b);
// The conjugate (the inverse of a unit quaternion).
Quaternion conjugate(const Quaternion& q);
// The rotation vector θ (axis × angle, |θ| ≤ π) of the unit quaternion q:
// log(R) of its rotation matrix.
Vector3 rotation_vector(const Quaternion& q);

}  // namespace cot::controllers
